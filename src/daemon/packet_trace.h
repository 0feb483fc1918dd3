// Internal: log.level trace names each packet anomaly the batcher counted (wrong size, bad
// CRC, late, bad measurement ids, invalid columns), rate-limited per kind.
#pragma once

#include <cstddef>

#include "persontrack/ouster/scan_batcher.h"

namespace persontrack::daemon {

// Compares the batcher's counters before and after one packet of `size` bytes.
void trace_packet_anomalies(const ouster::BatcherCounters& before,
                            const ouster::BatcherCounters& after, size_t size);

}  // namespace persontrack::daemon
