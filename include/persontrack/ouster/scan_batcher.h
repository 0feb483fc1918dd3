// Assembles lidar packets into full scans by frame_id, zero-filling what was lost.
#pragma once

#include <cstddef>
#include <cstdint>

#include "persontrack/ouster/lidar_scan.h"
#include "persontrack/ouster/packet_format.h"
#include "persontrack/ouster/sensor_info.h"

namespace persontrack::ouster {

struct BatcherCounters {
    uint64_t packets = 0;            // accepted lidar packets
    uint64_t wrong_size = 0;         // dropped: size fits no packet of this metadata
    uint64_t bad_crc = 0;            // dropped: CRC64 mismatch
    uint64_t bad_measurement_id = 0; // columns dropped: measurement id >= columns_per_frame
    uint64_t invalid_columns = 0;    // columns with status bit 0 clear
    uint64_t lost_columns = 0;       // columns never received in emitted scans
    uint64_t complete_scans = 0;
    uint64_t incomplete_scans = 0;
    uint64_t late_packets = 0;       // dropped: belonged to an already emitted scan
    uint64_t init_id_changes = 0;    // sensor restarts seen
    size_t last_wrong_size = 0;      // size of the last wrong-size packet, for the error message
};

class ScanBatcher {
public:
    explicit ScanBatcher(const SensorInfo& info);

    // Feeds one lidar UDP payload. Returns true when a scan finished; it is then moved into out.
    bool add(const uint8_t* packet, size_t size, LidarScan& out);
    // Emits the scan still being assembled (end of a capture). False if there is none.
    bool flush(LidarScan& out);

    const BatcherCounters& counters() const { return counters_; }
    const PacketFormat& format() const { return pf_; }

private:
    PacketFormat pf_;
    BatcherCounters counters_;
    // Implementation state lives in scan_batcher.cpp; kept as plain members there.
    LidarScan current_;
    LidarScan next_;
    bool have_current_ = false;
    bool have_next_ = false;
    bool emitted_any_ = false;
    uint16_t last_emitted_frame_ = 0;
    uint32_t init_id_ = 0;
    bool check_crc_ = false;
};

}  // namespace persontrack::ouster
