// The worker's live view (daemon_live.h): trails, the frame JSON, the pacing to max_fps.
#include "daemon_live.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "persontrack/zones/engine.h"
#include "persontrack/zones/site.h"

namespace persontrack::daemon {
namespace {

using Json = nlohmann::json;
using perception::PointLabel;

constexpr size_t kTrailLength = 40;     // positions a track's trail keeps (4 s at 10 Hz)
constexpr size_t kStaticPoints = 4000;  // background and ground points a frame carries, at most
constexpr size_t kMovingPoints = 6000;  // moving and person points, at most
constexpr float kCellM = 0.1f;          // one static point per 10 cm cell from above

double mm(double v) { return std::round(v * 1000) / 1000; }

// Static cells already sent this frame: a hashed bitmap (a collision only drops a point).
class CellSet {
public:
    bool insert(float x, float y) {
        const auto cx = static_cast<int64_t>(std::floor(x / kCellM));
        const auto cy = static_cast<int64_t>(std::floor(y / kCellM));
        const uint64_t h = (static_cast<uint64_t>(cx) * 73856093u) ^
                           (static_cast<uint64_t>(cy) * 19349663u);
        const size_t bit = h % bits_.size();
        if (bits_[bit]) return false;
        bits_[bit] = true;
        return true;
    }

private:
    std::vector<bool> bits_ = std::vector<bool>(1 << 18);
};

// Every moving and person point; background and ground one per 10 cm cell seen from above (a
// wall's column of returns is one point), at most kStaticPoints. Flat [x_cm, y_cm, label, ...]
// in the tracks' frame.
Json points_json(const perception::FrameResult& r, const perception::ScanPoints& p,
                 const LiveScene& scene) {
    const auto& labels = r.debug.point_labels;
    const size_t n = std::min(labels.size(), p.x.size());
    std::vector<int> flat;
    flat.reserve(3 * (kStaticPoints + 512));
    size_t moving = 0, still = 0;
    CellSet cells;
    for (size_t i = 0; i < n; ++i) {
        const PointLabel l = labels[i];
        if (l == PointLabel::None) continue;
        const bool dynamic = l == PointLabel::Moving || l == PointLabel::Person;
        if (dynamic ? moving >= kMovingPoints : still >= kStaticPoints) continue;
        zones::Vec3 v{p.x[i], p.y[i], p.z[i]};
        if (scene.site.set) v = zones::to_site(scene.site.pose, v);
        if (!dynamic && !cells.insert(static_cast<float>(v.x), static_cast<float>(v.y)))
            continue;
        ++(dynamic ? moving : still);
        flat.push_back(static_cast<int>(std::lround(v.x * 100)));
        flat.push_back(static_cast<int>(std::lround(v.y * 100)));
        flat.push_back(static_cast<int>(l));
    }
    return flat;
}

Json track_json(const perception::TrackOutput& t,
                const std::deque<std::pair<float, float>>* trail) {
    Json trail_json = Json::array();
    if (trail)
        for (const auto& [x, y] : *trail) trail_json.push_back({mm(x), mm(y)});
    return {{"id", t.id},
            {"state", perception::to_string(t.state)},
            {"x", mm(t.x)},
            {"y", mm(t.y)},
            {"z", mm(t.z)},
            {"vx", mm(t.vx)},
            {"vy", mm(t.vy)},
            {"width", mm(t.width)},
            {"length", mm(t.length)},
            {"height", mm(t.height)},
            {"points", t.points},
            {"age", t.age},
            {"trail", trail_json}};
}

Json zones_json(const ZoneOutput& z) {
    Json out = Json::array();
    const zones::ZoneSet& set = z.zone_set();
    const zones::ZoneState& state = z.zone_state();
    for (size_t i = 0; i < set.zones.size(); ++i) {
        const zones::Zone& zone = set.zones[i];
        Json pts = Json::array();
        for (const auto& p : zone.points) pts.push_back({mm(p.x), mm(p.y)});
        Json j = {{"name", zone.name}, {"kind", zones::to_string(zone.kind)}, {"points", pts}};
        if (i < state.total.size()) {
            j["entries"] = state.total[i].entries;
            j["exits"] = state.total[i].exits;
        }
        if (zone.kind == zones::ZoneKind::Count) j["occupancy"] = zones::occupancy(state, i);
        out.push_back(std::move(j));
    }
    return out;
}

Json sensor_json(const LiveScene& s) {
    return {{"model", s.sensor.prod_line},
            {"serial", s.sensor.prod_sn},
            {"mode", s.sensor.lidar_mode},
            {"tilt",
             {{"source", perception::to_string(s.tilt.source)},
              {"pitch_deg", mm(s.tilt.pitch_deg)},
              {"roll_deg", mm(s.tilt.roll_deg)},
              {"levelled", s.tilt.applied}}},
            {"site", s.site.set}};
}

}  // namespace

std::string live_frame_json(const perception::FrameResult& r, const perception::ScanPoints& points,
                            const std::map<uint32_t, std::deque<std::pair<float, float>>>& trails,
                            uint64_t time_ns, const std::string& status_json,
                            const LiveScene& scene) {
    Json tracks = Json::array();
    for (const auto& t : r.tracks) {
        const auto it = trails.find(t.id);
        tracks.push_back(track_json(t, it == trails.end() ? nullptr : &it->second));
    }
    Json j = {{"class", "FRAME"},
              {"frame_id", r.frame_id},
              {"time_ns", time_ns},
              {"background_ready", r.background_ready},
              {"view_moving", r.view_moving},
              {"sensor", sensor_json(scene)},
              {"tracks", std::move(tracks)},
              {"points", points_json(r, points, scene)},
              {"zones", zones_json(scene.zones)},
              {"status", Json::parse(status_json, nullptr, false)}};
    return j.dump();
}

LiveView::LiveView(output::HttpServer* server) : server_(server), timings_(make_live_timings()) {}

void LiveView::update_trails(const perception::FrameResult& r) {
    std::map<uint32_t, std::deque<std::pair<float, float>>> kept;
    for (const auto& t : r.tracks) {
        auto& trail = kept[t.id];
        const auto it = trails_.find(t.id);
        if (it != trails_.end()) trail = std::move(it->second);
        trail.emplace_back(t.x, t.y);
        if (trail.size() > kTrailLength) trail.pop_front();
    }
    trails_ = std::move(kept);  // ended tracks leave with their trails
}

void LiveView::frame(const perception::FrameResult& r, const perception::ScanPoints& points,
                     double processing_s, double latency_ms, uint64_t time_ns,
                     const LiveScene& scene) {
    if (!server_) return;
    output::add(timings_.pipeline, processing_s);
    output::add(timings_.latency, latency_ms * 1e-3);
    const perception::StageTimings& st = r.timings;
    const std::pair<const char*, double> stages[] = {{"view_motion", st.view_motion},
                                                     {"voxelize", st.voxelize},
                                                     {"background", st.background},
                                                     {"segmentation", st.segmentation},
                                                     {"classification", st.classification},
                                                     {"tracking", st.tracking},
                                                     {"upkeep", st.upkeep}};
    for (const auto& [name, ms] : stages) output::add(timings_.stages[name], ms * 1e-3);
    update_trails(r);
    const auto now = Clock::now();
    if (!server_->has_viewers() || now < next_frame_) return;
    next_frame_ = now + std::chrono::duration_cast<Clock::duration>(
                            std::chrono::duration<double>(1.0 / server_->max_fps()));
    server_->publish_frame(live_frame_json(r, points, trails_, time_ns, status_json_, scene));
}

void LiveView::status(const std::string& status_json, const LiveScene& scene) {
    if (!server_) return;
    status_json_ = status_json;
    server_->set_metrics(daemon_metrics_text(status_json, timings_, scene));
}

}  // namespace persontrack::daemon
