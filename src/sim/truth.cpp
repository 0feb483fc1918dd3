// Truth JSON lines with a fixed key order and 3-decimal numbers, so output is byte-stable.
#include "persontrack/sim/truth.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace persontrack::sim {

namespace {

void num(std::string& s, const char* key, double v) {
    char buf[64];
    if (std::abs(v) < 0.0005) v = 0.0;  // no "-0.000"
    std::snprintf(buf, sizeof buf, "\"%s\":%.3f,", key, v);
    s += buf;
}

void object(std::string& s, const ObjectTruth& o, bool person) {
    s += "{\"id\":" + std::to_string(o.id) + ",";
    if (!person) s += "\"kind\":\"" + o.kind + "\",";
    num(s, "x", o.x);
    num(s, "y", o.y);
    num(s, "z", o.z);
    num(s, "width", o.width);
    num(s, "length", o.length);
    num(s, "height", o.height);
    num(s, "heading", o.heading);
    s += "\"pose\":\"" + o.pose + "\",\"points\":" + std::to_string(o.points) +
         ",\"visible\":" + (o.visible ? "true" : "false");
    if (!o.site_keys.empty()) s += "," + o.site_keys;
    s += "}";
}

void objects(std::string& s, const char* key, const std::vector<ObjectTruth>& list, bool person) {
    s += "\"";
    s += key;
    s += "\":[";
    for (size_t i = 0; i < list.size(); ++i) {
        if (i) s += ",";
        object(s, list[i], person);
    }
    s += "]";
}

}  // namespace

std::string truth_line(const FrameTruth& t) {
    std::string s = "{\"frame_id\":" + std::to_string(t.frame_id) + ",\"sensor_time_ns\":\"" +
                    std::to_string(t.sensor_time_ns) + "\",\"index\":" + std::to_string(t.index) +
                    ",";
    if (!t.site_keys.empty()) s += t.site_keys + ",";
    objects(s, "persons", t.persons, true);
    s += ",";
    objects(s, "movers", t.movers, false);
    s += "}";
    return s;
}

FrameTruth parse_truth_line(const std::string& line) {
    FrameTruth t;
    try {
        const auto j = nlohmann::json::parse(line);
        t.frame_id = j.at("frame_id").get<uint16_t>();
        t.sensor_time_ns = std::stoull(j.at("sensor_time_ns").get<std::string>());
        t.index = j.value("index", 0);
        auto read = [](const nlohmann::json& a, std::vector<ObjectTruth>& out, bool person) {
            for (const auto& o : a) {
                ObjectTruth x;
                x.id = o.at("id").get<int>();
                x.kind = person ? "person" : o.at("kind").get<std::string>();
                x.x = o.at("x").get<double>();
                x.y = o.at("y").get<double>();
                x.z = o.at("z").get<double>();
                x.width = o.at("width").get<double>();
                x.length = o.at("length").get<double>();
                x.height = o.at("height").get<double>();
                x.heading = o.at("heading").get<double>();
                x.pose = o.at("pose").get<std::string>();
                x.points = o.at("points").get<int>();
                x.visible = o.at("visible").get<bool>();
                out.push_back(x);
            }
        };
        read(j.at("persons"), t.persons, true);
        read(j.at("movers"), t.movers, false);
    } catch (const std::exception& e) {
        throw std::runtime_error(std::string("truth line: ") + e.what());
    }
    return t;
}

}  // namespace persontrack::sim
