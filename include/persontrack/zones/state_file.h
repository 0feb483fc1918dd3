// The counters' state file: totals since the first start, so a restarted (or crashed) daemon
// continues them. Written atomically after every COUNTS line: at most one interval is lost.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "persontrack/zones/engine.h"

namespace persontrack::zones {

struct StateFileError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// PATH.tmp written and fsynced, renamed over PATH, the directory fsynced. Throws
// StateFileError naming the path.
void save_totals(const std::string& path, const ZoneSet& zones, const ZoneState& state,
                 uint64_t host_time_ns);
// Totals of the zones the file has with the same name and kind; returns how many zones were
// restored (0 when there is no file). Throws StateFileError for a file that is not ours.
int restore_totals(const std::string& path, const ZoneSet& zones, ZoneState& state);

}  // namespace persontrack::zones
