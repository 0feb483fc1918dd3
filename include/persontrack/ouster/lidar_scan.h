// One full sensor rotation in structure-of-arrays layout, staggered (as measured) order.
#pragma once

#include <cstdint>
#include <vector>

namespace persontrack::ouster {

struct LidarScan {
    int w = 0;  // columns per frame
    int h = 0;  // pixels per column

    // Per pixel, row-major [row * w + col], staggered.
    std::vector<uint32_t> range;   // mm, 0 = no return
    std::vector<uint32_t> range2;  // second return (dual profile), else empty
    std::vector<uint16_t> signal;
    std::vector<uint16_t> signal2;
    std::vector<uint8_t> reflectivity;
    std::vector<uint8_t> reflectivity2;
    std::vector<uint16_t> near_ir;
    std::vector<uint8_t> flags;
    std::vector<uint8_t> flags2;  // second return's flags (dual profile), else empty

    // Per column.
    std::vector<uint64_t> timestamp;  // ns
    std::vector<uint16_t> measurement_id;
    std::vector<uint32_t> status;         // bit 0: column valid
    std::vector<uint32_t> encoder_count;  // LEGACY only, else 0

    uint32_t frame_id = 0;  // 16 bits, 32 with the FUSA header
    uint32_t init_id = 0;
    uint64_t prod_sn = 0;

    // Packet-header alerts of the last packet of the scan (FW 2.2+ profiles).
    uint8_t countdown_thermal_shutdown = 0;
    uint8_t countdown_shot_limiting = 0;
    uint8_t thermal_shutdown = 0;
    uint8_t shot_limiting = 0;

    int packets = 0;        // packets that contributed
    int valid_columns = 0;  // columns with status bit 0 set

    LidarScan() = default;
    LidarScan(int width, int height, bool dual);
    void clear();  // zero every field, keep sizes
    bool complete() const { return valid_columns == w; }
    uint64_t sensor_time_ns() const;  // first valid column's timestamp, 0 if none
};

}  // namespace persontrack::ouster
