// Fused stream lines; key order is the contract (class first), numbers rounded as the daemon's.
#include "persontrack/fusion/fused_json.h"

#include <nlohmann/json.hpp>

#include "persontrack/output/track_json.h"

namespace persontrack::fusion {
namespace {

using Json = nlohmann::ordered_json;

double r2(double v) { return output::json_round(v, 100.0); }

Json track_object(const FusedTrack& t) {
    Json o;
    output::put_track_fields(o, {t.id, t.confirmed ? "confirmed" : "coasting", t.x, t.y, t.z, t.vx,
                                 t.vy, t.width, t.length, t.height, t.points, t.age, t.missed});
    o["sources"] = t.sources;
    return o;
}

const char* sensor_state(const SensorState& s) {
    if (s.offline_will && s.gone) return "offline";
    if (s.gone) return "silent";
    if (s.last_rx_s < 0) return s.offline_will ? "offline" : "waiting";
    return "live";
}

}  // namespace

std::string fused_version_line(const std::string& release) {
    Json j;
    j["class"] = "VERSION";
    j["release"] = release;
    j["proto_major"] = output::kProtoMajor;
    j["proto_minor"] = output::kProtoMinor;
    j["sensor"] = "fusion";
    j["frame"] = "site";
    return j.dump();
}

std::string fused_tracks_line(const FusedFrame& fr, uint64_t host_time_ns, double latency_ms) {
    Json j;
    j["class"] = "TRACKS";
    j["frame_id"] = fr.cycle;
    j["sensor_time_ns"] = std::to_string(host_time_ns);
    j["time"] = output::iso_time(host_time_ns);
    j["latency_ms"] = r2(latency_ms);
    j["frame"] = "site";
    Json inputs = Json::array();
    for (const auto& in : fr.inputs)
        inputs.push_back({{"sn", in.serial}, {"frame_id", in.frame_id}});
    j["inputs"] = std::move(inputs);
    Json tracks = Json::array();
    for (const auto& t : fr.tracks) tracks.push_back(track_object(t));
    j["tracks"] = std::move(tracks);
    return j.dump();
}

std::string fused_status_line(const Fusion& f, const FuseCounters& c, uint64_t host_time_ns,
                              double now_s) {
    Json j;
    j["class"] = "STATUS";
    j["time"] = output::iso_time(host_time_ns);
    j["uptime_s"] = r2(c.uptime_s);
    j["cycles"] = c.cycles;
    j["lines_in"] = c.lines_in;
    j["bad_lines"] = c.bad_lines;
    j["latency_ms_median"] = r2(c.latency_ms_median);
    j["latency_ms_max"] = r2(c.latency_ms_max);
    int confirmed = 0;
    for (const auto& t : f.tracks) confirmed += t.confirmed ? 1 : 0;
    j["tracks"] = confirmed;
    Json sensors = Json::array(), gone = Json::array();
    for (const auto& [key, s] : f.sensors) {
        Json o;
        o["sn"] = s.serial;
        o["source"] = key;
        o["state"] = sensor_state(s);
        o["frames"] = s.frames;
        o["silent_s"] = s.last_rx_s < 0 ? 0.0 : r2(now_s - s.last_rx_s);
        o["tracks"] = s.latest.tracks.size();
        o["no_pose_frames"] = s.no_pose_frames;
        sensors.push_back(std::move(o));
        if (s.gone || (s.offline_will && s.last_rx_s < 0)) gone.push_back(s.serial);
    }
    j["sensors"] = std::move(sensors);
    j["sensors_gone"] = std::move(gone);
    return j.dump();
}

}  // namespace persontrack::fusion
