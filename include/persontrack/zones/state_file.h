// The counters' state file: totals since the first start, so a restarted (or crashed) daemon
// continues them. Written atomically after every COUNTS line: at most one interval is lost.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "persontrack/zones/engine.h"

namespace persontrack::zones {

struct StateFileError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// The file's text: per zone its totals and, for the record, the occupancy at the save (a
// restarted daemon's tracks have new ids: its occupancy restarts from the tracks it sees).
std::string totals_text(const ZoneSet& zones, const ZoneState& state, uint64_t host_time_ns);
// PATH.tmp written and fsynced, renamed over PATH, the directory fsynced. Throws
// StateFileError naming the path.
void write_atomically(const std::string& path, const std::string& text);
void save_totals(const std::string& path, const ZoneSet& zones, const ZoneState& state,
                 uint64_t host_time_ns);
// Totals of the zones the file has with the same name and kind; returns how many zones were
// restored (0 when there is no file). Throws StateFileError for a file that is not ours, or
// not a regular file (a FIFO would block the read).
// `occupancy_at_save` (optional): per zone the occupancy the file recorded, -1 where none; it is
// reported, never restored.
int restore_totals(const std::string& path, const ZoneSet& zones, ZoneState& state,
                   std::vector<int64_t>* occupancy_at_save = nullptr);

}  // namespace persontrack::zones
