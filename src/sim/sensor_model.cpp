// Sensor description for the simulator: built-in OS1-32 or a metadata file, set to a mode.
#include "persontrack/sim/sensor_model.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "persontrack/ouster/metadata.h"
#include "persontrack/sim/builtin_sensors.h"

namespace persontrack::sim {

const char* builtin_os1_32_metadata() {
    // Beam intrinsics of a real OS-1-32-G, FW v2.1.1, 1024x10 (the SDK's test metadata).
    return R"({
    "beam_altitude_angles": [12.75, 10.03, 7.27, 4.47, 3.41, 2.35, 2.02, 1.65, 1.29, 0.93, 0.6,
        0.23, -0.13, -0.49, -0.83, -1.17, -1.54, -1.88, -2.24, -2.6, -2.96, -3.65, -4.36, -5.06,
        -5.76, -7.17, -8.57, -9.95, -11.31, -12.66, -14.01, -15.32],
    "beam_azimuth_angles": [-4.22, -4.23, -4.24, -4.24, -1.43, 1.44, -1.42, -4.24, 4.27, 1.4,
        -1.41, -4.23, 4.24, 1.37, -1.42, -4.23, 4.25, 1.41, -1.42, -4.24, 4.25, -1.43, 4.25,
        -1.42, 4.26, 4.25, 4.25, 4.23, 4.24, 4.24, 4.24, 4.24],
    "build_rev": "v2.1.1",
    "data_format": {"column_window": [0, 1023], "columns_per_frame": 1024,
        "columns_per_packet": 16,
        "pixel_shift_by_row": [0, 0, 0, 0, 8, 16, 8, 0, 24, 16, 8, 0, 24, 16, 8, 0, 24, 16, 8, 0,
            24, 8, 24, 8, 24, 24, 24, 24, 24, 24, 24, 24],
        "pixels_per_column": 32},
    "imu_to_sensor_transform": [1, 0, 0, 6.253, 0, 1, 0, -11.775, 0, 0, 1, 7.645, 0, 0, 0, 1],
    "lidar_mode": "1024x10",
    "lidar_origin_to_beam_origin_mm": 15.806,
    "lidar_to_sensor_transform": [-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 36.18, 0, 0, 0, 1],
    "prod_line": "OS-1-32-G",
    "prod_sn": "992101000280",
    "status": "RUNNING"
})";
}

namespace {

[[noreturn]] void fail(const SensorSpec&, const std::string& field, const std::string& why) {
    throw ScenarioError("sensor." + field + ": " + why);
}

}  // namespace

ouster::SensorInfo make_sensor_info(const SensorSpec& spec, const std::string& base_dir) {
    ouster::SensorInfo info;
    try {
        if (spec.metadata.empty()) {
            info = ouster::parse_metadata(builtin_os1_32_metadata());
        } else if (spec.metadata.rfind("builtin:", 0) == 0) {
            const char* json = builtin_sensor_metadata(spec.metadata.substr(8));
            if (!json)
                fail(spec, "metadata",
                     "unknown built-in '" + spec.metadata + "' (" + builtin_sensor_names() + ")");
            info = ouster::parse_metadata(json);
        } else {
            std::filesystem::path p(spec.metadata);
            if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
            info = ouster::load_metadata(p.string());
        }
    } catch (const ouster::MetadataError& e) {
        throw ScenarioError(std::string("sensor.metadata: ") + e.what());
    }
    int w = 0, fps = 0;
    if (std::sscanf(spec.lidar_mode.c_str(), "%dx%d", &w, &fps) != 2 ||
        (w != 512 && w != 1024 && w != 2048) || (fps != 10 && fps != 20) ||
        (w == 2048 && fps == 20))
        fail(spec, "lidar_mode",
             "'" + spec.lidar_mode +
                 "' (512x10, 512x20, 1024x10, 1024x20, "
                 "2048x10)");
    const int w0 = info.columns_per_frame > 0 ? info.columns_per_frame : 1024;
    for (int& s : info.pixel_shift_by_row)
        s = int(std::lround(double(s) * w / w0));  // shifts are a fixed angle per beam
    info.columns_per_frame = w;
    info.frames_per_second = fps;
    info.lidar_mode = spec.lidar_mode;
    // Columns whose encoder angle (360 * column / w) lies in the azimuth window.
    const auto& aw = spec.azimuth_window;
    if (aw[0] == 0 && aw[1] == 360) {
        info.column_window = {0, w - 1};
    } else {
        const int c0 = int(std::ceil(aw[0] * w / 360.0 - 1e-9)) % w;
        const int c1 = (int(std::floor(aw[1] * w / 360.0 + 1e-9)) + w) % w;
        info.column_window = {c0, c1};
    }
    info.columns_per_packet = 16;
    if (spec.profile == "LEGACY") {
        info.udp_profile_lidar = ouster::LidarProfile::Legacy;
    } else if (spec.profile == "RNG19_RFL8_SIG16_NIR16") {
        info.udp_profile_lidar = ouster::LidarProfile::RNG19_RFL8_SIG16_NIR16;
        if (info.fw_rev < "v2.2") info.fw_rev = "v2.3.0";  // the profile needs FW >= 2.2
    } else {
        fail(spec, "profile", "LEGACY or RNG19_RFL8_SIG16_NIR16");
    }
    info.init_id = spec.init_id;
    info.prod_sn = spec.prod_sn;
    if (info.timestamp_mode.empty()) info.timestamp_mode = "TIME_FROM_INTERNAL_OSC";
    info.udp_port_lidar = 7502;
    info.udp_port_imu = 7503;
    return info;
}

std::string metadata_json(const ouster::SensorInfo& info) {
    nlohmann::ordered_json j;
    auto mat = [](const ouster::Mat4& m) {  // row-major, as the sensor writes it
        std::vector<double> v;
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c) v.push_back(m(r, c));
        return v;
    };
    j["beam_altitude_angles"] = info.beam_altitude_angles;
    j["beam_azimuth_angles"] = info.beam_azimuth_angles;
    j["build_rev"] = info.fw_rev;
    nlohmann::ordered_json df;
    df["column_window"] = {info.column_window[0], info.column_window[1]};
    df["columns_per_frame"] = info.columns_per_frame;
    df["columns_per_packet"] = info.columns_per_packet;
    df["pixel_shift_by_row"] = info.pixel_shift_by_row;
    df["pixels_per_column"] = info.pixels_per_column;
    df["udp_profile_imu"] = "LEGACY";
    df["udp_profile_lidar"] = ouster::to_string(info.udp_profile_lidar);
    j["data_format"] = df;
    j["imu_to_sensor_transform"] = mat(info.imu_to_sensor_transform);
    j["initialization_id"] = info.init_id;
    j["lidar_mode"] = info.lidar_mode;
    j["lidar_origin_to_beam_origin_mm"] = info.lidar_origin_to_beam_origin_mm;
    j["lidar_to_sensor_transform"] = mat(info.lidar_to_sensor_transform);
    j["prod_line"] = info.prod_line;
    j["prod_sn"] = info.prod_sn;
    j["status"] = "RUNNING";
    j["timestamp_mode"] = info.timestamp_mode;
    j["udp_port_imu"] = info.udp_port_imu;
    j["udp_port_lidar"] = info.udp_port_lidar;
    j["simulated"] = true;
    return j.dump(4) + "\n";
}

}  // namespace persontrack::sim
