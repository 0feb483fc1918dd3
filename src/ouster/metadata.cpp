// Ouster metadata JSON -> SensorInfo, with the SDK's defaults for fields older firmware omits.
#include "persontrack/ouster/metadata.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "persontrack/ouster/packet_format.h"

namespace persontrack::ouster {

namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& field, const std::string& what) {
    throw MetadataError("metadata field '" + field + "' " + what);
}

// A member lookup that tolerates a missing or non-object parent.
const json* member(const json* obj, const char* key) {
    if (obj == nullptr || !obj->is_object()) return nullptr;
    auto it = obj->find(key);
    return it == obj->end() || it->is_null() ? nullptr : &*it;
}

// First of the candidate (object, key) places that holds the field.
struct Field {
    const json* value = nullptr;
    std::string name;
};
Field find(std::initializer_list<std::pair<const json*, std::string>> places) {
    Field f;
    for (const auto& [obj, key] : places) {
        if (f.name.empty() && obj != nullptr) f.name = key;  // name it as this layout would
        if (const json* v = member(obj, key.substr(key.rfind('.') + 1).c_str())) {
            f.value = v;
            f.name = key;
            return f;
        }
    }
    return f;
}

double number(const Field& f) {
    if (!f.value->is_number()) fail(f.name, "must be a number");
    return f.value->get<double>();
}

int integer(const Field& f) {
    if (!f.value->is_number_integer()) fail(f.name, "must be an integer");
    const auto v = f.value->get<int64_t>();
    if (v < -(int64_t(1) << 31) || v > (int64_t(1) << 31) - 1) fail(f.name, "is out of range");
    return int(v);
}

std::string text(const Field& f) {
    if (!f.value->is_string()) fail(f.name, "must be a string");
    return f.value->get<std::string>();
}

// Serial numbers appear as strings or as plain integers.
std::string id_text(const Field& f) {
    if (f.value->is_number_unsigned()) return std::to_string(f.value->get<uint64_t>());
    return text(f);
}

std::vector<double> numbers(const Field& f) {
    if (!f.value->is_array()) fail(f.name, "must be an array of numbers");
    std::vector<double> out;
    out.reserve(f.value->size());
    for (const json& v : *f.value) {
        if (!v.is_number()) fail(f.name, "must be an array of numbers");
        out.push_back(v.get<double>());
    }
    return out;
}

std::vector<int> integers(const Field& f) {
    if (!f.value->is_array()) fail(f.name, "must be an array of integers");
    std::vector<int> out;
    out.reserve(f.value->size());
    for (const json& v : *f.value) {
        if (!v.is_number_integer()) fail(f.name, "must be an array of integers");
        const auto x = v.get<int64_t>();
        if (x < -65536 || x > 65536) fail(f.name, "has an out-of-range value");
        out.push_back(int(x));
    }
    return out;
}

Mat4 mat4(const Field& f) {
    const std::vector<double> v = numbers(f);
    if (v.size() != 16) fail(f.name, "must hold 16 numbers (a row-major 4x4 matrix)");
    return Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(v.data());
}

LidarProfile lidar_profile(const Field& f) {
    const std::string s = text(f);
    for (const ProfileSpec& spec : kProfiles)
        if (s == spec.name) return spec.profile;
    if (s == "OFF") fail(f.name, "is OFF: the sensor sends no lidar data to track persons in");
    fail(f.name, "names an unsupported lidar profile \"" + s + "\"");
}

ImuProfile imu_profile(const Field& f) {
    const std::string s = text(f);
    for (ImuProfile p : {ImuProfile::Legacy, ImuProfile::Accel32Gyro32Nmea})
        if (s == to_string(p)) return p;
    // OFF (no IMU packets) or a future profile: lidar data decodes all the same.
    return ImuProfile::Legacy;
}

HeaderType header_type(const Field& f) {
    const std::string s = text(f);
    if (s == "STANDARD") return HeaderType::Standard;
    if (s == "FUSA") return HeaderType::Fusa;
    fail(f.name, "must be STANDARD or FUSA, not \"" + s + "\"");
}

// The SDK's default_lidar_origin_to_beam_origin(prod_line).
double default_beam_origin_mm(const std::string& prod_line) {
    if (prod_line.rfind("OS-0-", 0) == 0) return 27.67;
    if (prod_line.rfind("OS-1-", 0) == 0) return 15.806;
    if (prod_line.rfind("OS-2-", 0) == 0) return 13.762;
    return 12.163;  // gen-1 OS-1
}

// "1024x10" -> columns 1024, 10 Hz; false when it does not look like a mode.
bool parse_mode(const std::string& mode, int& cols, int& fps) {
    const auto x = mode.find('x');
    if (x == std::string::npos) return false;
    try {
        cols = std::stoi(mode.substr(0, x));
        fps = std::stoi(mode.substr(x + 1));
    } catch (const std::exception&) {
        return false;
    }
    return cols > 0 && fps > 0;
}

// FW 1.13 has no data_format; the SDK's default_data_format staggers in groups of four rows.
std::vector<int> default_pixel_shift(int h, int w) {
    const int step = w / 512 * 3;
    std::vector<int> shift(h);
    for (int r = 0; r < h; ++r) shift[r] = (3 - r % 4) * step;
    return shift;
}

// The JSON objects fields live in: nested (FW >= 2.4 / SDK >= 0.7) groups them, legacy keeps
// them at the top (r).
struct Sections {
    const json* r = nullptr;
    const json *si = nullptr, *cp = nullptr, *bi = nullptr, *li = nullptr, *ii = nullptr;
    const json* fmt = nullptr;  // lidar_data_format, else data_format, else none (FW 1.13)
    std::string fp;             // its name, for messages: "lidar_data_format." ...
};

Sections sections(const json& root) {
    Sections s;
    s.r = &root;
    s.si = member(s.r, "sensor_info");
    s.cp = member(s.r, "config_params");
    s.bi = member(s.r, "beam_intrinsics");
    s.li = member(s.r, "lidar_intrinsics");
    s.ii = member(s.r, "imu_intrinsics");
    const json* ldf = member(s.r, "lidar_data_format");
    s.fmt = ldf ? ldf : member(s.r, "data_format");
    s.fp = ldf ? "lidar_data_format." : "data_format.";
    return s;
}

json parse_root(const std::string& json_text) {
    json root;
    try {
        root = json::parse(json_text);
    } catch (const json::exception& e) {
        throw MetadataError(std::string("metadata is not valid JSON: ") + e.what());
    }
    if (!root.is_object()) throw MetadataError("metadata must be a JSON object");
    return root;
}

// Product, serial, firmware, init_id, timestamp mode; returns the lidar mode's column count.
int read_identity(const Sections& s, SensorInfo& info) {
    if (auto f = find({{s.si, "sensor_info.prod_line"}, {s.r, "prod_line"}}); f.value)
        info.prod_line = text(f);
    if (auto f = find({{s.si, "sensor_info.prod_sn"}, {s.r, "prod_sn"}}); f.value)
        info.prod_sn = id_text(f);
    if (auto f = find({{s.si, "sensor_info.build_rev"}, {s.r, "build_rev"}}); f.value)
        info.fw_rev = text(f);
    if (auto f = find({{s.si, "sensor_info.initialization_id"}, {s.r, "initialization_id"}});
        f.value) {
        const int64_t id = f.value->is_number_integer() ? f.value->get<int64_t>() : -1;
        if (id < 0 || id > 0xffffff) fail(f.name, "must be an integer in [0, 2^24)");
        info.init_id = uint32_t(id);
    }
    if (auto f = find({{s.cp, "config_params.timestamp_mode"}, {s.r, "timestamp_mode"}}); f.value)
        info.timestamp_mode = text(f);
    int mode_cols = 0;
    if (auto f = find({{s.cp, "config_params.lidar_mode"}, {s.r, "lidar_mode"}}); f.value) {
        info.lidar_mode = text(f);
        if (!parse_mode(info.lidar_mode, mode_cols, info.frames_per_second))
            fail(f.name, "must look like \"1024x10\"");
    }
    return mode_cols;
}

// Image size, columns per packet, staggering, fps; FW 1.13 (no data_format) from lidar_mode.
void read_data_format(const Sections& s, int mode_cols, SensorInfo& info) {
    if (!s.fmt) {  // one row per calibrated beam, columns from lidar_mode
        if (mode_cols == 0) fail("lidar_mode", "is missing (and there is no data_format)");
        info.pixels_per_column = int(info.beam_altitude_angles.size());
        info.columns_per_frame = mode_cols;
        info.pixel_shift_by_row = default_pixel_shift(info.pixels_per_column, mode_cols);
        return;
    }
    auto ppc = find({{s.fmt, s.fp + "pixels_per_column"}});
    auto cpf = find({{s.fmt, s.fp + "columns_per_frame"}});
    if (!ppc.value) fail(ppc.name, "is missing");
    if (!cpf.value) fail(cpf.name, "is missing");
    info.pixels_per_column = integer(ppc);
    info.columns_per_frame = integer(cpf);
    if (auto f = find({{s.fmt, s.fp + "columns_per_packet"}}); f.value)
        info.columns_per_packet = integer(f);
    if (auto f = find({{s.fmt, s.fp + "pixel_shift_by_row"}}); f.value)
        info.pixel_shift_by_row = integers(f);
    else
        info.pixel_shift_by_row.assign(std::max(info.pixels_per_column, 0), 0);
    if (auto f = find({{s.fmt, s.fp + "fps"}}); f.value) info.frames_per_second = integer(f);
}

// Every per-row table has one entry per row, sizes in range; then the azimuth window.
void check_shape(const Sections& s, const Field& alt, const Field& az, SensorInfo& info) {
    const int h = info.pixels_per_column, w = info.columns_per_frame;
    if (h <= 0 || h > 256) fail(s.fp + "pixels_per_column", "must be in [1, 256]");
    if (w <= 0 || w > 8192) fail(s.fp + "columns_per_frame", "must be in [1, 8192]");
    if (info.columns_per_packet <= 0 || info.columns_per_packet > w)
        fail(s.fp + "columns_per_packet", "must be in [1, columns_per_frame]");
    if (int(info.pixel_shift_by_row.size()) != h)
        fail(s.fp + "pixel_shift_by_row", "must have pixels_per_column entries");
    if (int(info.beam_altitude_angles.size()) != h)
        fail(alt.name, "must have pixels_per_column entries");
    if (int(info.beam_azimuth_angles.size()) != h)
        fail(az.name, "must have pixels_per_column entries");
    info.column_window = {0, w - 1};
    if (auto f = find({{s.fmt, s.fp + "column_window"}}); f.value) {
        const std::vector<int> cw = integers(f);
        if (cw.size() != 2) fail(f.name, "must hold two integers");
        info.column_window = {cw[0], cw[1]};
    }
}

void read_udp(const Sections& s, SensorInfo& info) {
    if (auto f = find({{s.fmt, s.fp + "udp_profile_lidar"},
                       {s.cp, "config_params.udp_profile_lidar"},
                       {s.r, "udp_profile_lidar"}});
        f.value)
        info.udp_profile_lidar = lidar_profile(f);
    if (auto f = find({{s.fmt, s.fp + "udp_profile_imu"},
                       {s.cp, "config_params.udp_profile_imu"},
                       {s.r, "udp_profile_imu"}});
        f.value)
        info.udp_profile_imu = imu_profile(f);
    // FW 3.2 names the header layout; before, only the FUSA profile had the FUSA header (SDK).
    info.header_type = default_header_type(info.udp_profile_lidar);
    if (auto f = find({{s.fmt, s.fp + "header_type"}, {s.cp, "config_params.header_type"}});
        f.value)
        info.header_type = header_type(f);
    const json* imu_fmt = member(s.r, "imu_data_format");
    if (auto f = find({{imu_fmt, "imu_data_format.imu_measurements_per_packet"}}); f.value)
        info.imu_measurements_per_packet = integer(f);
    if (info.imu_measurements_per_packet < 1 || info.imu_measurements_per_packet > 255)
        fail("imu_data_format.imu_measurements_per_packet", "must be in [1, 255]");
    if (auto f = find({{s.cp, "config_params.udp_port_lidar"}, {s.r, "udp_port_lidar"}}); f.value)
        info.udp_port_lidar = integer(f);
    if (auto f = find({{s.cp, "config_params.udp_port_imu"}, {s.r, "udp_port_imu"}}); f.value)
        info.udp_port_imu = integer(f);
    if (info.udp_port_lidar < 0 || info.udp_port_lidar > 65535)
        fail("udp_port_lidar", "is out of range");
    if (info.udp_port_imu < 0 || info.udp_port_imu > 65535) fail("udp_port_imu", "is out of range");
}

// Beam origin and the three transforms, each with the SDK's default when absent.
void read_transforms(const Sections& s, SensorInfo& info) {
    info.lidar_origin_to_beam_origin_mm = default_beam_origin_mm(info.prod_line);
    if (auto f = find({{s.bi, "beam_intrinsics.lidar_origin_to_beam_origin_mm"},
                       {s.r, "lidar_origin_to_beam_origin_mm"}});
        f.value)
        info.lidar_origin_to_beam_origin_mm = number(f);
    info.beam_to_lidar_transform = Mat4::Identity();
    info.beam_to_lidar_transform(0, 3) = info.lidar_origin_to_beam_origin_mm;
    if (auto f = find(
            {{s.bi, "beam_intrinsics.beam_to_lidar_transform"}, {s.r, "beam_to_lidar_transform"}});
        f.value)
        info.beam_to_lidar_transform = mat4(f);
    info.lidar_to_sensor_transform << -1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 36.18, 0, 0, 0, 1;
    if (auto f = find({{s.li, "lidar_intrinsics.lidar_to_sensor_transform"},
                       {s.r, "lidar_to_sensor_transform"}});
        f.value)
        info.lidar_to_sensor_transform = mat4(f);
    info.imu_to_sensor_transform << 1, 0, 0, 6.253, 0, 1, 0, -11.775, 0, 0, 1, 7.645, 0, 0, 0, 1;
    if (auto f = find(
            {{s.ii, "imu_intrinsics.imu_to_sensor_transform"}, {s.r, "imu_to_sensor_transform"}});
        f.value)
        info.imu_to_sensor_transform = mat4(f);
}

}  // namespace

SensorInfo parse_metadata(const std::string& json_text) {
    const json root = parse_root(json_text);
    const Sections s = sections(root);
    SensorInfo info;
    const int mode_cols = read_identity(s, info);
    const Field alt =
        find({{s.bi, "beam_intrinsics.beam_altitude_angles"}, {s.r, "beam_altitude_angles"}});
    const Field az =
        find({{s.bi, "beam_intrinsics.beam_azimuth_angles"}, {s.r, "beam_azimuth_angles"}});
    if (!alt.value) fail(alt.name, "is missing");
    if (!az.value) fail(az.name, "is missing");
    info.beam_altitude_angles = numbers(alt);
    info.beam_azimuth_angles = numbers(az);
    read_data_format(s, mode_cols, info);
    check_shape(s, alt, az, info);
    read_udp(s, info);
    read_transforms(s, info);
    return info;
}

SensorInfo load_metadata(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw MetadataError(path + ": cannot open metadata file");
    std::ostringstream ss;
    ss << in.rdbuf();
    try {
        return parse_metadata(ss.str());
    } catch (const MetadataError& e) {
        throw MetadataError(path + ": " + e.what());
    }
}

}  // namespace persontrack::ouster
