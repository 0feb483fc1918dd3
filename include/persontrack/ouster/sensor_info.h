// Sensor description parsed from an Ouster metadata JSON (legacy flat or nested).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace persontrack::ouster {

// Every lidar profile of the current SDK; their layouts: kProfiles in packet_format.h.
enum class LidarProfile {
    Legacy,                             // FW < 2.2 default: 16 columns per packet, status word
    RNG19_RFL8_SIG16_NIR16,             // single return, 12-byte channel blocks
    RNG15_RFL8_NIR8,                    // low data rate, 4-byte channel blocks
    RNG19_RFL8_SIG16_NIR16_DUAL,        // two returns, 16-byte channel blocks
    FIVE_WORD_PIXEL,                    // two returns, 20-byte blocks
    FUSA_RNG15_RFL8_NIR8_DUAL,          // functional-safety firmware: two low-rate returns
    RNG15_RFL8_NIR8_DUAL,               // two low-rate returns, 8-byte blocks
    RNG15_RFL8_NIR8_ZONE16,             // FW 3.2 zone monitor, low rate + zone mask
    RNG19_RFL8_SIG16_NIR16_ZONE16,      // FW 3.2 zone monitor, single return + zone mask
    RNG15_RFL8_WIN8,                    // low rate with window, no NEAR_IR
    RNG19_RFL8_SIG16_ZONE16_DUAL,       // two returns + zone mask, no NEAR_IR
    RNG19_RFL8_SIG16_NIR16_RGB16,       // single return + colour
    RNG19_RFL8_SIG16_NIR16_RGB16_DUAL,  // two returns + colour
};

// Packet header layout (FW 3.2 metadata key lidar_data_format.header_type).
enum class HeaderType { Standard, Fusa };

enum class ImuProfile {
    Legacy,             // 48-byte packets, one sample each
    Accel32Gyro32Nmea,  // FW 3.2: header, NMEA block, imu_measurements_per_packet samples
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
    HeaderType header_type = HeaderType::Standard;
    int imu_measurements_per_packet = 1;  // ACCEL32_GYRO32_NMEA only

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

const char* to_string(LidarProfile profile);  // the metadata name (packet_format.cpp's table)
const char* to_string(ImuProfile profile);

}  // namespace persontrack::ouster
