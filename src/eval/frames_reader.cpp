// Line-by-line readers for truth and tracks JSON Lines, with errors naming file, line and field.
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "persontrack/eval/frames.h"

namespace persontrack::eval {
namespace {

using nlohmann::json;

struct Where {
    const std::string& name;
    size_t line;
};

[[noreturn]] void fail(const Where& w, const std::string& field, const std::string& problem) {
    throw InputError(w.name + ":" + std::to_string(w.line) + ": field '" + field + "': " + problem);
}

const json& need(const json& o, const char* key, const Where& w, const std::string& prefix = "") {
    auto it = o.find(key);
    if (it == o.end()) fail(w, prefix + key, "missing");
    return *it;
}

double number(const json& o, const char* key, const Where& w, const std::string& prefix = "") {
    const json& v = need(o, key, w, prefix);
    if (!v.is_number()) fail(w, prefix + key, "not a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(w, prefix + key, "not finite");
    return d;
}

uint32_t frame_id(const json& o, const Where& w) {
    const json& v = need(o, "frame_id", w);
    if (!v.is_number_integer() || v.get<int64_t>() < 0 || v.get<int64_t>() > 0xffffffffLL)
        fail(w, "frame_id", "not a non-negative integer");
    return static_cast<uint32_t>(v.get<int64_t>());
}

// 64-bit ns times travel as strings; numbers are accepted too. Absent means 0.
uint64_t time_ns(const json& o, const Where& w) {
    auto it = o.find("sensor_time_ns");
    if (it == o.end()) return 0;
    if (it->is_number_unsigned()) return it->get<uint64_t>();
    if (!it->is_string()) fail(w, "sensor_time_ns", "not a string of digits");
    const std::string& s = it->get_ref<const std::string&>();
    if (s.empty() || s.size() > 20 || s.find_first_not_of("0123456789") != std::string::npos)
        fail(w, "sensor_time_ns", "not a string of digits");
    try {
        return std::stoull(s);
    } catch (const std::exception&) {
        fail(w, "sensor_time_ns", "out of range");
    }
}

json parse_line(const std::string& line, const Where& w) {
    json j = json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded()) throw InputError(w.name + ":" + std::to_string(w.line) + ": not JSON");
    if (!j.is_object())
        throw InputError(w.name + ":" + std::to_string(w.line) + ": not a JSON object");
    return j;
}

std::vector<TruthObject> truth_objects(const json& o, const char* key, const Where& w,
                                       bool persons) {
    std::vector<TruthObject> out;
    auto it = o.find(key);
    if (it == o.end()) return out;  // a frame without movers simply omits them
    if (!it->is_array()) fail(w, key, "not an array");
    for (size_t i = 0; i < it->size(); ++i) {
        const json& e = (*it)[i];
        const std::string prefix = std::string(key) + "[" + std::to_string(i) + "].";
        if (!e.is_object())
            fail(w, std::string(key) + "[" + std::to_string(i) + "]", "not an object");
        TruthObject t;
        const json& id = need(e, "id", w, prefix);
        if (!id.is_number_integer()) fail(w, prefix + "id", "not an integer");
        t.id = id.get<int>();
        t.x = number(e, "x", w, prefix);
        t.y = number(e, "y", w, prefix);
        t.z = e.contains("z") ? number(e, "z", w, prefix) : 0.0;
        t.height = e.contains("height") ? number(e, "height", w, prefix) : 0.0;
        const json& pts = need(e, "points", w, prefix);
        if (!pts.is_number_integer()) fail(w, prefix + "points", "not an integer");
        t.points = pts.get<int>();
        const json& vis = need(e, "visible", w, prefix);
        if (!vis.is_boolean()) fail(w, prefix + "visible", "not true/false");
        t.visible = vis.get<bool>();
        if (persons) {
            t.kind = "person";
        } else {
            auto k = e.find("kind");
            t.kind = (k != e.end() && k->is_string()) ? k->get<std::string>() : "mover";
        }
        out.push_back(std::move(t));
    }
    return out;
}

template <typename Fn>
void for_each_line(const std::string& text, const std::string& name, Fn fn) {
    std::istringstream in(text);
    std::string line;
    size_t n = 0;
    while (std::getline(in, line)) {
        ++n;
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        fn(parse_line(line, Where{name, n}), Where{name, n});
    }
}

std::string slurp(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw NoInputError(path + ": cannot open for reading");
    std::ostringstream ss;
    ss << f.rdbuf();
    if (f.bad()) throw NoInputError(path + ": read error");
    return ss.str();
}

std::vector<TrackObject> track_list(const json& tracks, const std::string& key, const Where& w) {
    if (!tracks.is_array()) fail(w, key, "not an array");
    std::vector<TrackObject> out;
    for (size_t i = 0; i < tracks.size(); ++i) {
        const json& e = tracks[i];
        const std::string prefix = key + "[" + std::to_string(i) + "].";
        if (!e.is_object()) fail(w, key + "[" + std::to_string(i) + "]", "not an object");
        TrackObject t;
        const json& id = need(e, "id", w, prefix);
        if (!id.is_number_integer()) fail(w, prefix + "id", "not an integer");
        t.id = id.get<int64_t>();
        const json& st = need(e, "state", w, prefix);
        if (!st.is_string()) fail(w, prefix + "state", "not a string");
        t.state = st.get<std::string>();
        t.x = number(e, "x", w, prefix);
        t.y = number(e, "y", w, prefix);
        t.z = e.contains("z") ? number(e, "z", w, prefix) : 0.0;
        out.push_back(std::move(t));
    }
    return out;
}

}  // namespace

std::vector<TruthFrame> parse_truth(const std::string& text, const std::string& name) {
    std::vector<TruthFrame> frames;
    for_each_line(text, name, [&](const json& j, const Where& w) {
        TruthFrame f;
        f.frame_id = frame_id(j, w);
        f.sensor_time_ns = time_ns(j, w);
        f.persons = truth_objects(j, "persons", w, true);
        f.movers = truth_objects(j, "movers", w, false);
        frames.push_back(std::move(f));
    });
    return frames;
}

std::vector<TrackFrame> parse_tracks(const std::string& text, const std::string& name) {
    std::vector<TrackFrame> frames;
    for_each_line(text, name, [&](const json& j, const Where& w) {
        auto cls = j.find("class");
        if (cls == j.end() || !cls->is_string()) fail(w, "class", "missing");
        if (cls->get_ref<const std::string&>() != "TRACKS") return;
        TrackFrame f;
        f.frame_id = frame_id(j, w);
        f.sensor_time_ns = time_ns(j, w);
        f.latency_ms = j.contains("latency_ms") ? number(j, "latency_ms", w) : 0.0;
        f.tracks = track_list(need(j, "tracks", w), "tracks", w);
        if (j.contains("tentative")) f.tentative = track_list(j["tentative"], "tentative", w);
        frames.push_back(std::move(f));
    });
    return frames;
}

std::vector<TruthFrame> read_truth(const std::string& path) {
    return parse_truth(slurp(path), path);
}
std::vector<TrackFrame> read_tracks(const std::string& path) {
    return parse_tracks(slurp(path), path);
}

}  // namespace persontrack::eval
