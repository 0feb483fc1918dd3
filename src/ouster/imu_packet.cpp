// LEGACY IMU packet: u64 sys/accel/gyro timestamps at 0/8/16, accel xyz f32 at 24, gyro xyz at 36.
#include "persontrack/ouster/imu_packet.h"

#include <cmath>
#include <cstring>

namespace persontrack::ouster {

std::optional<ImuSample> parse_imu_packet(const uint8_t* data, size_t size) {
    if (data == nullptr || size != kImuPacketSize) return std::nullopt;
    ImuSample s;
    std::memcpy(&s.sys_timestamp_ns, data + 0, 8);
    std::memcpy(&s.accel_timestamp_ns, data + 8, 8);
    std::memcpy(&s.gyro_timestamp_ns, data + 16, 8);
    std::memcpy(s.accel_g, data + 24, 12);
    std::memcpy(s.gyro_dps, data + 36, 12);
    return s;
}

bool imu_packet_plausible(const uint8_t* p, size_t size) {
    if (p == nullptr || size != 48) return false;
    uint64_t ts[3];
    float v[6];
    std::memcpy(ts, p, sizeof ts);
    std::memcpy(v, p + 24, sizeof v);
    const bool zero = ts[0] == 0 && ts[1] == 0 && ts[2] == 0;
    auto close = [](uint64_t a, uint64_t b) { return (a > b ? a - b : b - a) <= 1000000000ull; };
    if (!zero && !(close(ts[0], ts[1]) && close(ts[0], ts[2]))) return false;
    for (int i = 0; i < 6; ++i)
        if (!std::isfinite(v[i]) || std::abs(v[i]) > (i < 3 ? 16.0f : 4000.0f)) return false;
    return true;
}

void write_imu_packet(const ImuSample& s, uint8_t* out) {
    std::memcpy(out + 0, &s.sys_timestamp_ns, 8);
    std::memcpy(out + 8, &s.accel_timestamp_ns, 8);
    std::memcpy(out + 16, &s.gyro_timestamp_ns, 8);
    std::memcpy(out + 24, s.accel_g, 12);
    std::memcpy(out + 36, s.gyro_dps, 12);
}

}  // namespace persontrack::ouster
