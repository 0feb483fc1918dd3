// LEGACY IMU packet: u64 sys/accel/gyro timestamps at 0/8/16, accel xyz f32 at 24, gyro xyz at 36.
#include "persontrack/ouster/imu_packet.h"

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

void write_imu_packet(const ImuSample& s, uint8_t* out) {
    std::memcpy(out + 0, &s.sys_timestamp_ns, 8);
    std::memcpy(out + 8, &s.accel_timestamp_ns, 8);
    std::memcpy(out + 16, &s.gyro_timestamp_ns, 8);
    std::memcpy(out + 24, s.accel_g, 12);
    std::memcpy(out + 36, s.gyro_dps, 12);
}

}  // namespace persontrack::ouster
