// Parses the daemon lines the fusion needs; anything else is skipped, a broken line counted.
#include "persontrack/fusion/sensor_lines.h"

#include <cmath>
#include <nlohmann/json.hpp>

namespace persontrack::fusion {
namespace {

using nlohmann::json;

double num(const json& o, const char* key) {
    const auto it = o.find(key);
    if (it == o.end() || !it->is_number()) return 0.0;
    const double v = it->get<double>();
    return std::isfinite(v) ? v : 0.0;
}

bool read_track(const json& t, SensorTrack& out) {
    if (!t.is_object() || !t.contains("id") || !t["id"].is_number_integer()) return false;
    out.id = t["id"].get<int64_t>();
    out.confirmed = t.value("state", std::string("confirmed")) != "coasting";
    out.x = num(t, "x"), out.y = num(t, "y"), out.z = num(t, "z");
    out.vx = num(t, "vx"), out.vy = num(t, "vy");
    out.width = num(t, "width"), out.length = num(t, "length"), out.height = num(t, "height");
    out.points = int(num(t, "points"));
    return true;
}

}  // namespace

LineKind line_kind(const std::string& line) {
    // The class is the first key (protocol.md): no full parse to tell the kind.
    if (line.rfind("{\"class\":\"TRACKS\"", 0) == 0) return LineKind::Tracks;
    if (line.rfind("{\"class\":\"VERSION\"", 0) == 0) return LineKind::Version;
    if (line.rfind("{\"class\":\"STATUS\"", 0) == 0)
        return line.find("\"state\":\"offline\"") != std::string::npos ? LineKind::Offline
                                                                       : LineKind::Other;
    if (line.rfind("{\"class\":", 0) == 0) return LineKind::Other;
    return LineKind::Bad;
}

bool parse_version(const std::string& line, SensorVersion& out) {
    const json j = json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object()) return false;
    out.serial = j.value("sensor_sn", std::string());
    out.frame = j.value("frame", std::string("sensor"));
    out.has_pose = false;
    if (const auto s = j.find("site"); s != j.end() && s->is_object()) {
        out.pose = {num(*s, "x"),       num(*s, "y"),         num(*s, "z"),
                    num(*s, "yaw_deg"), num(*s, "pitch_deg"), num(*s, "roll_deg")};
        out.has_pose = true;
    }
    return true;
}

bool parse_tracks(const std::string& line, SensorFrame& out) {
    const json j = json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object()) return false;
    const auto tracks = j.find("tracks");
    const auto fid = j.find("frame_id");
    if (tracks == j.end() || !tracks->is_array() || fid == j.end() || !fid->is_number_unsigned())
        return false;
    out.frame_id = uint32_t(fid->get<uint64_t>());
    out.sensor_time_ns = 0;
    if (const auto t = j.find("sensor_time_ns"); t != j.end() && t->is_string()) {
        const std::string& s = t->get_ref<const std::string&>();
        if (s.empty() || s.size() > 19 || s.find_first_not_of("0123456789") != std::string::npos)
            return false;
        out.sensor_time_ns = std::stoull(s);
    }
    out.tracks.clear();
    for (const auto& t : *tracks) {
        SensorTrack st;
        if (!read_track(t, st)) return false;
        out.tracks.push_back(st);
    }
    return true;
}

void frame_to_site(const zones::SitePose& pose, SensorFrame& frame) {
    for (auto& t : frame.tracks) {
        const zones::Vec3 p = zones::to_site(pose, {t.x, t.y, t.z});
        const zones::Vec3 v = zones::rotate_to_site(pose, {t.vx, t.vy, 0});
        t.x = p.x, t.y = p.y, t.z = p.z, t.vx = v.x, t.vy = v.y;
    }
}

}  // namespace persontrack::fusion
