// LEGACY IMU packet: u64 sys/accel/gyro timestamps at 0/8/16, accel xyz f32 at 24, gyro xyz at 36.
// ACCEL32_GYRO32_NMEA: 32-byte header, NMEA block, 36-byte samples, 32-byte footer.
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

namespace {

constexpr size_t kHeaderSize = 32, kFooterSize = 32;
constexpr uint16_t kImuPacketType = 2;  // FW 3.2 packet header: 1 lidar, 2 IMU

// v: accel xyz in g, then gyro xyz in deg/s.
bool sample_plausible(const float* v) {
    for (int i = 0; i < 6; ++i)
        if (!std::isfinite(v[i]) || std::abs(v[i]) > (i < 3 ? 16.0f : 4000.0f)) return false;
    return true;
}

// One ACCEL32_GYRO32_NMEA sample, converted to the LEGACY units; false when marked invalid.
bool read_measurement(const uint8_t* m, ImuSample& s) {
    uint16_t status = 0;
    std::memcpy(&status, m + 10, 2);
    if ((status & 1) == 0) return false;  // the SDK skips these too
    float v[6];
    std::memcpy(&s.sys_timestamp_ns, m, 8);
    s.accel_timestamp_ns = s.gyro_timestamp_ns = s.sys_timestamp_ns;
    std::memcpy(v, m + 12, sizeof v);
    for (int i = 0; i < 3; ++i) {
        s.accel_g[i] = float(v[i] / kStandardGravity);
        s.gyro_dps[i] = float(v[3 + i] * 180.0 / kPi<double>);
    }
    return true;
}

}  // namespace

ImuFormat make_imu_format(const SensorInfo& info) {
    ImuFormat f;
    f.profile = info.udp_profile_imu;
    if (f.profile == ImuProfile::Accel32Gyro32Nmea) {
        f.measurements = info.imu_measurements_per_packet;
        f.packet_size = kHeaderSize + kImuNmeaBlockSize +
                        size_t(f.measurements) * kImuMeasurementSize + kFooterSize;
    }
    return f;
}

bool parse_imu_samples(const ImuFormat& f, const uint8_t* data, size_t size,
                       std::vector<ImuSample>& out) {
    out.clear();
    if (data == nullptr || size != f.packet_size) return false;
    if (f.profile == ImuProfile::Legacy) {
        out.push_back(*parse_imu_packet(data, size));
        return true;
    }
    const uint8_t* m = data + kHeaderSize + kImuNmeaBlockSize;
    ImuSample s;
    for (int i = 0; i < f.measurements; ++i, m += kImuMeasurementSize)
        if (read_measurement(m, s)) out.push_back(s);
    return true;
}

bool imu_packet_plausible(const ImuFormat& f, const uint8_t* p, size_t size) {
    if (f.profile == ImuProfile::Legacy) return imu_packet_plausible(p, size);
    if (p == nullptr || size != f.packet_size) return false;
    uint16_t type = 0;
    std::memcpy(&type, p, 2);
    if (type != kImuPacketType) return false;
    const uint8_t* m = p + kHeaderSize + kImuNmeaBlockSize;
    ImuSample s;
    for (int i = 0; i < f.measurements; ++i, m += kImuMeasurementSize) {
        if (!read_measurement(m, s)) continue;
        const float v[6] = {s.accel_g[0],  s.accel_g[1],  s.accel_g[2],
                            s.gyro_dps[0], s.gyro_dps[1], s.gyro_dps[2]};
        if (!sample_plausible(v)) return false;
    }
    return true;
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
    return sample_plausible(v);
}

void write_imu_packet(const ImuSample& s, uint8_t* out) {
    std::memcpy(out + 0, &s.sys_timestamp_ns, 8);
    std::memcpy(out + 8, &s.accel_timestamp_ns, 8);
    std::memcpy(out + 16, &s.gyro_timestamp_ns, 8);
    std::memcpy(out + 24, s.accel_g, 12);
    std::memcpy(out + 36, s.gyro_dps, 12);
}

}  // namespace persontrack::ouster
