// JSON line formatting for the track stream; key order is part of the contract (`class` first).
#include "persontrack/output/track_json.h"

#include <cmath>
#include <cstdio>
#include <ctime>
#include <nlohmann/json.hpp>

namespace persontrack::output {
namespace {

using Json = nlohmann::ordered_json;  // keeps insertion order, so `class` stays first

double r3(double v) { return json_round(v, 1000.0); }
double r2(double v) { return json_round(v, 100.0); }

Json track_object(const perception::TrackOutput& t) {
    Json o;
    put_track_fields(o, {t.id, perception::to_string(t.state), t.x, t.y, t.z, t.vx, t.vy, t.width,
                         t.length, t.height, t.points, t.age, t.missed});
    return o;
}

}  // namespace

// Millimetre / mm-per-second resolution is far below the sensor's noise; keeps lines short.
double json_round(double v, double scale) {
    if (!std::isfinite(v))
        return 0.0;  // JSON has no NaN/Inf; a broken value must not break clients
    return std::round(v * scale) / scale;
}

void put_track_fields(Json& o, const TrackFields& t) {
    o["id"] = t.id;
    o["state"] = t.state;  // the wire names (frame_result.cpp)
    o["x"] = r3(t.x);
    o["y"] = r3(t.y);
    o["z"] = r3(t.z);
    o["vx"] = r3(t.vx);
    o["vy"] = r3(t.vy);
    o["width"] = r3(t.width);
    o["length"] = r3(t.length);
    o["height"] = r3(t.height);
    o["points"] = t.points;
    o["age"] = t.age;
    o["missed"] = t.missed;
}

std::string iso_time(uint64_t host_time_ns) {
    const std::time_t secs = static_cast<std::time_t>(host_time_ns / 1000000000ull);
    const unsigned ms = static_cast<unsigned>((host_time_ns / 1000000ull) % 1000ull);
    std::tm tm{};
    gmtime_r(&secs, &tm);
    char buf[40];
    const size_t n = std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
    std::snprintf(buf + n, sizeof buf - n, ".%03uZ", ms);
    return buf;
}

std::string tracks_line(const perception::FrameResult& result, uint64_t host_time_ns,
                        double latency_ms) {
    Json j;
    j["class"] = "TRACKS";
    j["frame_id"] = result.frame_id;
    j["sensor_time_ns"] = std::to_string(result.sensor_time_ns);
    j["time"] = iso_time(host_time_ns);
    j["latency_ms"] = r2(latency_ms);
    Json tracks = Json::array();
    for (const auto& t : result.tracks) tracks.push_back(track_object(t));
    j["tracks"] = std::move(tracks);
    if (!result.tentative.empty()) {  // only when the params asked for them
        Json tentative = Json::array();
        for (const auto& t : result.tentative) tentative.push_back(track_object(t));
        j["tentative"] = std::move(tentative);
    }
    return j.dump();
}

std::string version_line(const VersionInfo& info) {
    Json j;
    j["class"] = "VERSION";
    j["release"] = info.release;
    j["proto_major"] = kProtoMajor;
    j["proto_minor"] = kProtoMinor;
    j["sensor"] = info.sensor;
    j["lidar_mode"] = info.lidar_mode;
    j["preset"] = info.preset;
    return j.dump();
}

std::string status_line(const StatusCounters& s) {
    Json j;
    j["class"] = "STATUS";
    j["time"] = iso_time(s.host_time_ns);
    j["uptime_s"] = r2(s.uptime_s);
    j["packets"] = s.packets;
    j["packets_dropped"] = s.packets_dropped;
    j["lost_columns"] = s.lost_columns;
    j["frames"] = s.frames;
    j["frames_processed"] = s.frames_processed;
    j["frames_skipped"] = s.frames_skipped;
    j["latency_ms_mean"] = r2(s.latency_ms_mean);
    j["latency_ms_max"] = r2(s.latency_ms_max);
    j["clients"] = s.clients;
    j["clients_dropped_lines"] = s.clients_dropped_lines;
    j["tracks"] = s.tracks;
    j["background_ready"] = s.background_ready;
    return j.dump();
}

std::string error_line(const std::string& message, uint64_t host_time_ns) {
    Json j;
    j["class"] = "ERROR";
    j["time"] = iso_time(host_time_ns);
    j["message"] = message;
    return j.dump();
}

}  // namespace persontrack::output
