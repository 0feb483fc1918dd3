// Metadata parsing: every sample file, legacy/nested equivalence, SDK defaults, clear errors.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "persontrack/ouster/metadata.h"
#include "support/paths.h"

using namespace persontrack::ouster;
using nlohmann::json;

namespace {

std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::string error_of(const std::string& text) {
    try {
        parse_metadata(text);
    } catch (const MetadataError& e) {
        return e.what();
    }
    return "";
}

// A minimal legacy document that parses.
json minimal() {
    json j;
    j["lidar_mode"] = "512x10";
    j["prod_line"] = "OS-2-32-U0";
    j["beam_altitude_angles"] = std::vector<double>(32, 1.0);
    j["beam_azimuth_angles"] = std::vector<double>(32, -2.0);
    j["data_format"] = {{"pixels_per_column", 32},
                        {"columns_per_frame", 512},
                        {"columns_per_packet", 16},
                        {"pixel_shift_by_row", std::vector<int>(32, 3)}};
    return j;
}

}  // namespace

// Proves every metadata file shipped with the SDK tests parses into a consistent sensor.
TEST_CASE("every sample metadata file parses") {
    PT_REQUIRE_SAMPLES();
    int files = 0;
    for (const auto& dir : {pt_test::samples_dir(), pt_test::samples_dir() / "metadata",
                            pt_test::samples_dir() / "fw1.14_lossy"}) {
        for (const auto& e : std::filesystem::directory_iterator(dir)) {
            const std::string name = e.path().filename().string();
            if (e.path().extension() != ".json" || name.find("digest") != std::string::npos)
                continue;
            INFO(name);
            const SensorInfo info = load_metadata(e.path().string());
            CHECK(info.pixels_per_column > 0);
            CHECK(info.columns_per_frame >= 512);
            CHECK(int(info.beam_altitude_angles.size()) == info.pixels_per_column);
            CHECK(int(info.pixel_shift_by_row.size()) == info.pixels_per_column);
            CHECK(info.beam_to_lidar_transform(0, 3) > 0);
            ++files;
        }
    }
    CHECK(files >= 15);
}

// Proves the nested (FW >= 2.4) and legacy layouts of the same sensor give equal values.
TEST_CASE("legacy and nested metadata of one sensor are equal") {
    PT_REQUIRE_SAMPLES();
    for (const char* base : {"2_5_0_os-992146000760-128", "3_0_1_os-122246000293-128"}) {
        INFO(base);
        const auto dir = pt_test::samples_dir() / "metadata";
        const SensorInfo n = load_metadata((dir / (std::string(base) + ".json")).string());
        const SensorInfo l = load_metadata((dir / (std::string(base) + "_legacy.json")).string());
        CHECK(n.prod_line == l.prod_line);
        CHECK(n.prod_sn == l.prod_sn);
        CHECK(n.fw_rev == l.fw_rev);
        CHECK(n.init_id == l.init_id);
        CHECK(n.lidar_mode == l.lidar_mode);
        CHECK(n.pixels_per_column == l.pixels_per_column);
        CHECK(n.columns_per_frame == l.columns_per_frame);
        CHECK(n.columns_per_packet == l.columns_per_packet);
        CHECK(n.column_window == l.column_window);
        CHECK(n.pixel_shift_by_row == l.pixel_shift_by_row);
        CHECK(n.udp_profile_lidar == l.udp_profile_lidar);
        CHECK(n.beam_altitude_angles == l.beam_altitude_angles);
        CHECK(n.beam_azimuth_angles == l.beam_azimuth_angles);
        CHECK(n.beam_to_lidar_transform == l.beam_to_lidar_transform);
        CHECK(n.lidar_to_sensor_transform == l.lidar_to_sensor_transform);
        CHECK(n.imu_to_sensor_transform == l.imu_to_sensor_transform);
        CHECK(n.lidar_origin_to_beam_origin_mm == l.lidar_origin_to_beam_origin_mm);
        CHECK(n.udp_port_lidar == l.udp_port_lidar);
        CHECK(n.udp_port_imu == l.udp_port_imu);
    }
}

// Proves the FW 1.13 defaults: no data_format, beam origin by product line, SDK stagger.
TEST_CASE("FW 1.13 metadata gets the SDK defaults") {
    PT_REQUIRE_SAMPLES();
    const SensorInfo info = load_metadata(
        (pt_test::samples_dir() / "metadata/1_13_os1-991937000062-32A02_legacy.json").string());
    CHECK(info.pixels_per_column == 64);  // one row per calibrated beam
    CHECK(info.columns_per_frame == 1024);
    CHECK(info.lidar_origin_to_beam_origin_mm == Approx(15.806));  // OS-1
    CHECK(info.beam_to_lidar_transform(0, 3) == Approx(15.806));
    CHECK(info.pixel_shift_by_row[0] == 18);
    CHECK(info.pixel_shift_by_row[1] == 12);
    CHECK(info.pixel_shift_by_row[2] == 6);
    CHECK(info.pixel_shift_by_row[3] == 0);
    CHECK(info.udp_profile_lidar == LidarProfile::Legacy);
}

// Proves defaults for every optional field and per-product-line beam origins.
TEST_CASE("missing optional fields take the SDK defaults") {
    json j = minimal();
    SensorInfo info = parse_metadata(j.dump());
    CHECK(info.lidar_origin_to_beam_origin_mm == Approx(13.762));  // OS-2
    CHECK(info.lidar_to_sensor_transform(2, 3) == Approx(36.18));
    CHECK(info.lidar_to_sensor_transform(0, 0) == -1);
    CHECK(info.imu_to_sensor_transform(0, 3) == Approx(6.253));
    CHECK(info.udp_port_lidar == 7502);
    CHECK(info.udp_port_imu == 7503);
    CHECK(info.column_window == std::array<int, 2>{0, 511});
    CHECK(info.frames_per_second == 10);
    j["prod_line"] = "OS-0-128";
    CHECK(parse_metadata(j.dump()).lidar_origin_to_beam_origin_mm == Approx(27.67));
    j["prod_line"] = "OS-1-64";
    CHECK(parse_metadata(j.dump()).lidar_origin_to_beam_origin_mm == Approx(15.806));
    j.erase("prod_line");
    CHECK(parse_metadata(j.dump()).lidar_origin_to_beam_origin_mm == Approx(12.163));
}

// Proves bad metadata gives one line naming the field, never a crash or a silent default.
TEST_CASE("missing or wrong-typed fields are named in the error") {
    CHECK(error_of("").find("not valid JSON") != std::string::npos);
    CHECK(error_of("[1,2]").find("JSON object") != std::string::npos);
    json j = minimal();
    j.erase("beam_altitude_angles");
    CHECK(error_of(j.dump()) == "metadata field 'beam_altitude_angles' is missing");
    j = minimal();
    j["beam_azimuth_angles"] = "oops";
    CHECK(error_of(j.dump()) == "metadata field 'beam_azimuth_angles' must be an array of numbers");
    j = minimal();
    j["data_format"]["pixels_per_column"] = "32";
    CHECK(error_of(j.dump()) ==
          "metadata field 'data_format.pixels_per_column' must be an integer");
    j = minimal();
    j["data_format"]["pixels_per_column"] = 16;
    CHECK(error_of(j.dump()).find("pixel_shift_by_row") != std::string::npos);
    j = minimal();
    j["lidar_to_sensor_transform"] = {1, 2, 3};
    CHECK(error_of(j.dump()).find("'lidar_to_sensor_transform' must hold 16 numbers") !=
          std::string::npos);
    j = minimal();
    j["data_format"]["udp_profile_lidar"] = "FANCY";
    CHECK(error_of(j.dump()).find("unsupported lidar profile \"FANCY\"") != std::string::npos);
    j = minimal();
    j["lidar_mode"] = 1024;
    CHECK(error_of(j.dump()) == "metadata field 'lidar_mode' must be a string");
    j = minimal();
    j["data_format"]["columns_per_frame"] = -5;
    CHECK(error_of(j.dump()).find("columns_per_frame") != std::string::npos);
    j = minimal();
    j["data_format"]["columns_per_packet"] = 0;
    CHECK(error_of(j.dump()).find("columns_per_packet") != std::string::npos);
    j = minimal();
    j["udp_port_lidar"] = 70000;
    CHECK(error_of(j.dump()).find("udp_port_lidar") != std::string::npos);
    // Nested layout names the nested path.
    json n;
    n["beam_intrinsics"] = {{"beam_altitude_angles", {1, 2}}};
    CHECK(error_of(n.dump()) == "metadata field 'beam_intrinsics.beam_azimuth_angles' is missing");
    CHECK_THROWS_WITH(load_metadata("/nonexistent/x.json"),
                      "/nonexistent/x.json: cannot open metadata file");
}

// Proves random bytes and random mutations of a real file give an error or a sensor, no crash.
TEST_CASE("random input never crashes the metadata parser") {
    std::mt19937 rng(7);
    const std::string base = minimal().dump();
    int parsed = 0, rejected = 0;
    for (int i = 0; i < 3000; ++i) {
        std::string text;
        if (i % 2) {
            text.resize(rng() % 300);
            for (auto& c : text) c = char(rng());
        } else {
            text = base;  // mutate a valid document: flip, drop or insert characters
            for (int k = 0; k < 1 + int(rng() % 4); ++k) {
                const size_t at = rng() % text.size();
                switch (rng() % 3) {
                    case 0:
                        text[at] = char(rng());
                        break;
                    case 1:
                        text.erase(at, 1);
                        break;
                    default:
                        text.insert(at, 1, "0123456789-.e[]{}\",:"[rng() % 20]);
                }
            }
        }
        try {
            const SensorInfo s = parse_metadata(text);
            CHECK(int(s.beam_altitude_angles.size()) == s.pixels_per_column);
            ++parsed;
        } catch (const MetadataError&) {
            ++rejected;
        }
    }
    CHECK(parsed + rejected == 3000);
    CHECK(rejected > 0);
}
