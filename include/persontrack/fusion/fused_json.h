// The fusion's stream lines: the daemon's protocol (docs/protocol.md) with "frame":"site",
// global ids and each track's `sources`; STATUS names the sensors and those gone silent.
#pragma once

#include <cstdint>
#include <string>

#include "persontrack/fusion/fusion.h"

namespace persontrack::fusion {

std::string fused_version_line(const std::string& release);
// latency_ms: last input line received -> this line written.
std::string fused_tracks_line(const FusedFrame& frame, uint64_t host_time_ns, double latency_ms);

struct FuseCounters {
    double uptime_s = 0;
    uint64_t lines_in = 0, bad_lines = 0, cycles = 0;
    double latency_ms_median = 0, latency_ms_max = 0;  // over the last STATUS period
};
std::string fused_status_line(const Fusion& f, const FuseCounters& c, uint64_t host_time_ns,
                              double now_s);

}  // namespace persontrack::fusion
