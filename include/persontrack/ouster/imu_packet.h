// IMU packets: LEGACY (48 bytes: three timestamps, accelerometer in g, gyroscope in deg/s) and
// FW 3.2's ACCEL32_GYRO32_NMEA (header, NMEA block, N samples in m/s^2 and rad/s, footer).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "persontrack/numeric.h"
#include "persontrack/ouster/sensor_info.h"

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
    double gyro_radps(int axis) const { return gyro_dps[axis] * kPi<double> / 180.0; }
};

// nullopt when the size is not 48 bytes.
std::optional<ImuSample> parse_imu_packet(const uint8_t* data, size_t size);
// What a real IMU sends, beyond the size: the three timestamps within 1 s of each other (all
// zero accepted), accelerations finite within 16 g, angular rates finite within 4000 deg/s.
// Random 48-byte datagrams fail it; the daemon counts those as imu_packets_bad.
bool imu_packet_plausible(const uint8_t* packet, size_t size);
// The inverse, for the simulator: writes 48 bytes.
void write_imu_packet(const ImuSample& sample, uint8_t* out);

// The IMU packets a sensor of this metadata sends (ouster_core parsing.cpp's IMU layout).
struct ImuFormat {
    ImuProfile profile = ImuProfile::Legacy;
    int measurements = 1;  // samples per packet
    size_t packet_size = kImuPacketSize;
};
constexpr size_t kImuNmeaBlockSize = 100;   // u64 NMEA timestamp, 85-char sentence, padding
constexpr size_t kImuMeasurementSize = 36;  // u64 ts, u16 id, u16 status, 3+3 f32
ImuFormat make_imu_format(const SensorInfo& info);

// The valid samples of one packet of the format (legacy: one), in g and deg/s whatever the
// profile, into out (cleared; its capacity is reused). false when the size does not fit.
bool parse_imu_samples(const ImuFormat& f, const uint8_t* data, size_t size,
                       std::vector<ImuSample>& out);
// imu_packet_plausible for every sample of a packet of the format (and an IMU packet_type).
bool imu_packet_plausible(const ImuFormat& f, const uint8_t* packet, size_t size);

}  // namespace persontrack::ouster
