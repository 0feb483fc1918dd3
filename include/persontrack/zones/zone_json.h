// The stream's ZONE and COUNTS lines (docs/protocol.md), key order part of the contract.
#pragma once

#include <cstdint>
#include <string>

#include "persontrack/zones/engine.h"

namespace persontrack::zones {

// Where in the stream an event happened: the scan it came from.
struct FrameRef {
    uint32_t frame_id = 0;
    uint64_t sensor_time_ns = 0;
    uint64_t host_time_ns = 0;
};

std::string zone_line(const ZoneSet& zones, const ZoneEvent& e, const FrameRef& at);
// Every count zone and line (exclude zones have no counts): this interval and since start.
std::string counts_line(const ZoneSet& zones, const ZoneState& state, uint64_t host_time_ns,
                        double interval_s);

}  // namespace persontrack::zones
