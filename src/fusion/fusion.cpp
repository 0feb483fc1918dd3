// The fusion's sensors: their versions, frames on the host clock, silence and cycles.
#include "persontrack/fusion/fusion.h"

#include <cmath>

namespace persontrack::fusion {
namespace {

// How fast the clock offset may creep up (s per s) when every line came late: it follows
// drift between the sensor's oscillator and the host without jumping on a slow line.
constexpr double kOffsetCreep = 1e-3;
// A sample this far from the offset is a sensor restart or a clock step: start afresh.
constexpr double kOffsetJump_s = 1.0;

// Sensor time on the host clock: sensor time + the smallest (receive - sensor) difference seen,
// so network and queueing delays do not shift a frame, and clocks of different sensors agree.
double host_time_of(SensorState& s, uint64_t sensor_time_ns, double now_s) {
    if (sensor_time_ns == 0) return now_s;  // a stream without sensor time: receive time
    const double sample = now_s - double(sensor_time_ns) * 1e-9;
    if (!s.has_offset || std::abs(sample - s.offset_s) > kOffsetJump_s) {
        s.offset_s = sample;
        s.has_offset = true;
    } else {
        const double since = s.last_rx_s >= 0 ? std::max(0.0, now_s - s.last_rx_s) : 0.0;
        s.offset_s = std::min(sample, s.offset_s + kOffsetCreep * since);
    }
    return double(sensor_time_ns) * 1e-9 + s.offset_s;
}

SensorState& sensor(Fusion& f, const std::string& key) {
    SensorState& s = f.sensors[key];
    if (s.key.empty()) s.key = key, s.serial = key;
    return s;
}

void cut_links(Fusion& f, SensorState& s) {
    s.links.clear();
    s.fresh = false;
    (void)f;
}

}  // namespace

Fusion make_fusion(const FuseParams& p) {
    Fusion f;
    f.p = p;
    return f;
}

void on_version(Fusion& f, const std::string& key, const SensorVersion& v, double now_s) {
    SensorState& s = sensor(f, key);
    const bool keep_pose = s.has_version && s.version.has_pose && !v.has_pose;
    const zones::SitePose pose = s.version.pose;
    s.version = v;
    if (keep_pose) s.version.pose = pose, s.version.has_pose = true;  // a --pose given by hand
    s.has_version = true;
    if (!v.serial.empty()) s.serial = v.serial;
    (void)now_s;
}

bool on_tracks(Fusion& f, const std::string& key, SensorFrame frame, double now_s) {
    SensorState& s = sensor(f, key);
    const bool site = s.has_version && s.version.frame == "site";
    if (!site && !(s.has_version && s.version.has_pose)) {
        ++s.no_pose_frames;
        return false;
    }
    if (!site) frame_to_site(s.version.pose, frame);
    s.latest_time_s = host_time_of(s, frame.sensor_time_ns, now_s);
    s.last_rx_s = now_s;
    s.gone = s.offline_will = false;
    std::map<int64_t, int64_t> kept;  // links of tracks the sensor still reports
    for (const auto& t : frame.tracks)
        if (const auto it = s.links.find(t.id); it != s.links.end()) kept.insert(*it);
    s.links = std::move(kept);
    s.latest = std::move(frame);
    s.fresh = true;
    ++s.frames;
    if (f.pending_since_s < 0) f.pending_since_s = now_s;
    return true;
}

void on_offline(Fusion& f, const std::string& key, double now_s) {
    SensorState& s = sensor(f, key);
    s.offline_will = true;
    (void)now_s;
}

bool cycle_ready(const Fusion& f, double now_s) {
    if (f.pending_since_s < 0) return false;
    if (now_s - f.pending_since_s >= f.p.cycle_wait_s) return true;
    for (const auto& [key, s] : f.sensors)
        if (s.has_version && !s.gone && s.last_rx_s >= 0 && !s.fresh) return false;
    return true;
}

std::vector<std::string> check_silence(Fusion& f, double now_s) {
    std::vector<std::string> gone;
    for (auto& [key, s] : f.sensors) {
        if (s.gone || s.last_rx_s < 0) continue;
        if (s.offline_will || now_s - s.last_rx_s > f.p.silence_s) {
            s.gone = true;
            cut_links(f, s);
            gone.push_back(key);
        }
    }
    return gone;
}

}  // namespace persontrack::fusion
