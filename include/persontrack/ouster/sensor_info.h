// Sensor description parsed from an Ouster metadata JSON (legacy flat or nested).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace persontrack::ouster {

enum class LidarProfile {
    Legacy,                       // FW < 2.2 default: 16 columns per packet, column status word
    RNG19_RFL8_SIG16_NIR16,       // single return, 12-byte channel blocks
    RNG15_RFL8_NIR8,              // low data rate, 4-byte channel blocks
    RNG19_RFL8_SIG16_NIR16_DUAL,  // two returns, 16-byte channel blocks
};

enum class ImuProfile {
    Legacy,  // 48-byte packets
    Other,   // a newer profile (e.g. ACCEL32_GYRO32_NMEA) this build does not decode
};

using Mat4 = Eigen::Matrix4d;  // homogeneous transform; metadata JSON holds it row-major

struct SensorInfo {
    std::string prod_line;  // e.g. "OS-1-32-G"
    std::string prod_sn;
    std::string fw_rev;          // build_rev / image_rev, e.g. "v2.1.1"
    std::string lidar_mode;      // e.g. "1024x10"
    std::string timestamp_mode;  // e.g. "TIME_FROM_INTERNAL_OSC", "TIME_FROM_PTP_1588"
    uint32_t init_id = 0;

    // Data format.
    int pixels_per_column = 0;  // H: 16/32/64/128
    int columns_per_packet = 16;
    int columns_per_frame = 0;   // W: 512/1024/2048
    int frames_per_second = 10;  // 10 or 20, from lidar_mode
    std::array<int, 2> column_window{0, 0};
    std::vector<int> pixel_shift_by_row;  // H entries
    LidarProfile udp_profile_lidar = LidarProfile::Legacy;
    ImuProfile udp_profile_imu = ImuProfile::Legacy;

    // Geometry.
    std::vector<double> beam_altitude_angles;           // degrees, H entries
    std::vector<double> beam_azimuth_angles;            // degrees, H entries
    Mat4 beam_to_lidar_transform = Mat4::Identity();    // translation in mm
    Mat4 lidar_to_sensor_transform = Mat4::Identity();  // translation in mm
    Mat4 imu_to_sensor_transform = Mat4::Identity();    // translation in mm
    double lidar_origin_to_beam_origin_mm = 0.0;

    // UDP destination ports the sensor sends to (0 when unknown).
    int udp_port_lidar = 7502;
    int udp_port_imu = 7503;
};

const char* to_string(LidarProfile profile);

}  // namespace persontrack::ouster
