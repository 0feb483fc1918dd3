// LidarScan storage: sized once, cleared in place between scans (no reallocation).
#include "persontrack/ouster/lidar_scan.h"

#include <algorithm>

namespace persontrack::ouster {

LidarScan::LidarScan(int width, int height, bool dual) : w(width), h(height) {
    const size_t n = size_t(width) * size_t(height);
    range.resize(n);
    signal.resize(n);
    reflectivity.resize(n);
    near_ir.resize(n);
    flags.resize(n);
    if (dual) {
        range2.resize(n);
        signal2.resize(n);
        reflectivity2.resize(n);
        flags2.resize(n);
    }
    timestamp.resize(width);
    measurement_id.resize(width);
    status.resize(width);
    encoder_count.resize(width);
}

namespace {
template <typename T>
void zero(std::vector<T>& v) {
    std::fill(v.begin(), v.end(), T(0));
}
}  // namespace

void LidarScan::clear() {
    zero(range);
    zero(range2);
    zero(signal);
    zero(signal2);
    zero(reflectivity);
    zero(reflectivity2);
    zero(near_ir);
    zero(flags);
    zero(flags2);
    zero(timestamp);
    zero(measurement_id);
    zero(status);
    zero(encoder_count);
    frame_id = 0;
    init_id = 0;
    prod_sn = 0;
    countdown_thermal_shutdown = countdown_shot_limiting = thermal_shutdown = shot_limiting = 0;
    packets = 0;
    valid_columns = 0;
}

uint64_t LidarScan::sensor_time_ns() const {
    for (size_t c = 0; c < status.size(); ++c)
        if (status[c] & 1u) return timestamp[c];
    return 0;
}

}  // namespace persontrack::ouster
