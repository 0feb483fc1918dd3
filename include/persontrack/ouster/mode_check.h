// Tells a stream in another lidar mode than the metadata's when the packet sizes
// still fit (same profile and channel count, e.g. 1024x10 packets under 2048x10 metadata).
#pragma once

#include <cstdint>
#include <string>

#include "persontrack/ouster/lidar_scan.h"
#include "persontrack/ouster/packet_format.h"
#include "persontrack/ouster/scan_batcher.h"
#include "persontrack/ouster/sensor_info.h"

namespace persontrack::ouster {

struct ModeCheck {
    int narrow_run = 0;             // scans in a row holding only the lower half of the columns
    uint64_t seen_bad_ids = 0;      // batcher's bad_measurement_id at the last scan
    uint64_t seen_wide = 0;         // batcher's wide_packets at the last scan
    bool mismatched = false;        // established (reported once) and not yet recovered
    uint64_t mismatched_scans = 0;  // scans not processed because of it (STATUS)
};

struct ModeVerdict {
    bool drop = false;       // the scan's geometry is wrong: do not process it
    std::string reason;      // set once, when the mismatch is established: what is wrong
    std::string error;       // the same with what the daemon then does (scans not processed)
    bool recovered = false;  // the stream fits the metadata again
};

// Scans in a row that must look narrower before it is called a mismatch (not packet loss).
constexpr int kNarrowScans = 3;

// Packets of a wider mode since the last scan that make it a mismatch: a short run, never one.
constexpr uint64_t kWidePackets = 4;

// Called for every scan the batcher emits, with its counters after that scan and the metadata
// it was batched with.
ModeVerdict check_mode(ModeCheck& st, const LidarScan& scan, const BatcherCounters& counters,
                       const SensorInfo& info);

}  // namespace persontrack::ouster
