// LEGACY 48-byte IMU packet: three timestamps, accelerometer (g) and gyroscope (deg/s).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

namespace persontrack::ouster {

constexpr size_t kImuPacketSize = 48;
constexpr double kStandardGravity = 9.80665;  // m/s^2 per g

struct ImuSample {
    uint64_t sys_timestamp_ns = 0;
    uint64_t accel_timestamp_ns = 0;
    uint64_t gyro_timestamp_ns = 0;
    float accel_g[3] = {0, 0, 0};
    float gyro_dps[3] = {0, 0, 0};

    double accel_mps2(int axis) const { return accel_g[axis] * kStandardGravity; }
    double gyro_radps(int axis) const { return gyro_dps[axis] * 3.14159265358979323846 / 180.0; }
};

// nullopt when the size is not 48 bytes.
std::optional<ImuSample> parse_imu_packet(const uint8_t* data, size_t size);
// What a real IMU sends, beyond the size: the three timestamps within 1 s of each other (all
// zero accepted), accelerations finite within 16 g, angular rates finite within 4000 deg/s.
// Random 48-byte datagrams fail it; the daemon counts those as imu_packets_bad.
bool imu_packet_plausible(const uint8_t* packet, size_t size);
// The inverse, for the simulator: writes 48 bytes.
void write_imu_packet(const ImuSample& sample, uint8_t* out);

}  // namespace persontrack::ouster
