// Zone counting scored against truth (zone_score.h).
#include "persontrack/eval/zone_score.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "persontrack/zones/engine.h"

namespace persontrack::eval {
namespace {

using zones::TrackPoint;

struct Run {
    std::vector<zones::ZoneEvent> events;
    std::map<uint32_t, std::vector<int64_t>> occupancy;  // frame_id -> per zone
};

void step(const zones::ZoneSet& set, zones::ZoneState& st, Run& run, uint32_t frame_id,
          uint64_t time_ns, std::vector<TrackPoint> points) {
    // As the daemon: exclude zones filter the reported (confirmed) tracks, update() the others.
    std::vector<TrackPoint> reported, kept;
    for (const auto& t : points) (t.tentative ? kept : reported).push_back(t);
    const std::vector<bool> keep = zones::reported(set, st, reported);
    for (size_t i = 0; i < reported.size(); ++i)
        if (keep[i]) kept.push_back(reported[i]);
    for (auto& e : zones::update(set, st, double(time_ns) * 1e-9, kept))
        if (e.how != "born" && e.how != "lost") run.events.push_back(e);  // the counted ones
    std::vector<int64_t> occ;
    for (size_t z = 0; z < set.zones.size(); ++z) occ.push_back(zones::occupancy(st, z));
    run.occupancy[frame_id] = occ;
}

TrackPoint site_point(const ZoneScoreParams& p, bool in_site, int64_t id, double x, double y,
                      double z, bool seen) {
    const zones::Vec3 v = in_site ? zones::Vec3{x, y, z} : zones::to_site(p.pose, {x, y, z});
    return {id, v.x, v.y, v.z, seen};
}

Run truth_run(const zones::ZoneSet& set, const std::vector<TruthFrame>& truth,
              const ZoneScoreParams& p) {
    zones::ZoneState st = zones::make_state(set);
    Run run;
    for (const auto& f : truth) {
        std::vector<TrackPoint> pts;
        for (const auto& o : f.persons)
            pts.push_back(site_point(p, false, o.id, o.x, o.y, o.z, true));
        step(set, st, run, f.frame_id, f.sensor_time_ns, std::move(pts));
    }
    return run;
}

Run tracks_run(const zones::ZoneSet& set, const std::vector<TrackFrame>& tracks,
               const ZoneScoreParams& p) {
    zones::ZoneState st = zones::make_state(set);
    Run run;
    for (const auto& f : tracks) {
        std::vector<TrackPoint> pts;
        for (const auto& t : f.tracks)
            if (t.state != "tentative")
                pts.push_back(
                    site_point(p, p.tracks_in_site, t.id, t.x, t.y, t.z, t.state != "coasting"));
        for (const auto& t : f.tentative) {  // their crossings count once they are confirmed
            pts.push_back(site_point(p, p.tracks_in_site, t.id, t.x, t.y, t.z, true));
            pts.back().tentative = true;
        }
        step(set, st, run, f.frame_id, f.sensor_time_ns, std::move(pts));
    }
    return run;
}

std::vector<double> times_of(const Run& r, size_t zone, const std::string& event) {
    std::vector<double> t;
    for (const auto& e : r.events)
        if (e.zone == zone && e.event == event) t.push_back(e.time_s);
    return t;
}

// One-to-one in time order: each true event takes the earliest counted one within match_s.
int64_t matched(const std::vector<double>& truth, const std::vector<double>& counted, double gap) {
    int64_t n = 0;
    size_t j = 0;
    for (double t : truth) {
        while (j < counted.size() && counted[j] < t - gap) ++j;
        if (j < counted.size() && counted[j] <= t + gap) {
            ++n;
            ++j;
        }
    }
    return n;
}

}  // namespace

double DirectionScore::accuracy() const {
    if (truth == 0) return counted == 0 ? 1.0 : 0.0;
    return std::max(0.0, 1.0 - double(std::llabs(counted - truth)) / double(truth));
}

double DirectionScore::timely() const { return truth ? double(matched) / double(truth) : 1.0; }

double ZoneMetrics::accuracy() const {
    int64_t err = 0, truth = 0;
    for (const auto& d : directions) {
        err += std::llabs(d.counted - d.truth);
        truth += d.truth;
    }
    return truth ? std::max(0.0, 1.0 - double(err) / double(truth)) : (err ? 0.0 : 1.0);
}

double ZoneMetrics::timely() const {
    int64_t m = 0, truth = 0;
    for (const auto& d : directions) {
        m += d.matched;
        truth += d.truth;
    }
    return truth ? double(m) / double(truth) : 1.0;
}

ZoneMetrics score_zones(const zones::ZoneSet& set, const std::vector<TruthFrame>& truth,
                        const std::vector<TrackFrame>& tracks, const ZoneScoreParams& p) {
    const Run t = truth_run(set, truth, p), c = tracks_run(set, tracks, p);
    ZoneMetrics m;
    m.truth_events = t.events;
    m.track_events = c.events;
    for (size_t z = 0; z < set.zones.size(); ++z) {
        const zones::Zone& zone = set.zones[z];
        if (zone.kind == zones::ZoneKind::Exclude) continue;
        const bool line = zone.kind == zones::ZoneKind::Line;
        for (const char* ev : line ? std::vector<const char*>{"in", "out"}
                                   : std::vector<const char*>{"enter", "exit"}) {
            const auto tt = times_of(t, z, ev), ct = times_of(c, z, ev);
            m.directions.push_back({zone.name, ev, int64_t(tt.size()), int64_t(ct.size()),
                                    matched(tt, ct, p.match_s)});
        }
        if (line) continue;
        OccupancyScore o{zone.name};
        for (const auto& [fid, occ] : c.occupancy) {
            const auto it = t.occupancy.find(fid);
            if (it == t.occupancy.end()) continue;
            const double e = std::abs(double(occ[z] - it->second[z]));
            ++o.frames;
            o.frames_off += e > 0;
            o.abs_error_sum += e;
        }
        m.occupancy.push_back(o);
    }
    return m;
}

std::string zone_metrics_text(const ZoneMetrics& m) {
    std::string out = "zone counting (crossings; matched = within 1 s of a true one)\n";
    char buf[200];
    std::snprintf(buf, sizeof buf, "  %-16s %-6s %6s %8s %8s %9s\n", "zone", "event", "true",
                  "counted", "matched", "accuracy");
    out += buf;
    for (const auto& d : m.directions) {
        std::snprintf(buf, sizeof buf, "  %-16s %-6s %6lld %8lld %8lld %8.2f%%\n", d.zone.c_str(),
                      d.event.c_str(), (long long)d.truth, (long long)d.counted,
                      (long long)d.matched, 100 * d.accuracy());
        out += buf;
    }
    std::snprintf(buf, sizeof buf, "  counting accuracy %.2f %%, matched in time %.2f %%\n",
                  100 * m.accuracy(), 100 * m.timely());
    out += buf;
    for (const auto& o : m.occupancy) {
        std::snprintf(buf, sizeof buf,
                      "  occupancy %-16s mean abs error %.3f persons, frames off %.2f %% of %lld\n",
                      o.zone.c_str(), o.frames ? o.abs_error_sum / double(o.frames) : 0.0,
                      o.frames ? 100.0 * double(o.frames_off) / double(o.frames) : 0.0,
                      (long long)o.frames);
        out += buf;
    }
    return out;
}

std::string zone_metrics_json(const ZoneMetrics& m) {
    nlohmann::ordered_json j;
    j["counting_accuracy"] = m.accuracy();
    j["matched_in_time"] = m.timely();
    auto& dirs = j["directions"] = nlohmann::ordered_json::array();
    for (const auto& d : m.directions)
        dirs.push_back({{"zone", d.zone},
                        {"event", d.event},
                        {"true", d.truth},
                        {"counted", d.counted},
                        {"matched", d.matched},
                        {"accuracy", d.accuracy()}});
    auto& occ = j["occupancy"] = nlohmann::ordered_json::array();
    for (const auto& o : m.occupancy)
        occ.push_back({{"zone", o.zone},
                       {"frames", o.frames},
                       {"frames_off", o.frames_off},
                       {"mean_abs_error", o.frames ? o.abs_error_sum / double(o.frames) : 0.0}});
    return j.dump();
}

std::string zone_events_jsonl(const zones::ZoneSet& set, const ZoneMetrics& m) {
    std::vector<std::pair<const zones::ZoneEvent*, const char*>> all;
    for (const auto& e : m.truth_events) all.push_back({&e, "truth"});
    for (const auto& e : m.track_events) all.push_back({&e, "tracks"});
    std::stable_sort(all.begin(), all.end(), [](const auto& a, const auto& b) {
        return a.first->time_s < b.first->time_s;
    });
    std::string out;
    for (const auto& [e, source] : all) {
        nlohmann::ordered_json j{{"source", source},
                                 {"zone", set.zones[e->zone].name},
                                 {"event", e->event},
                                 {"how", e->how},
                                 {"track", e->track},
                                 {"time_s", e->time_s},
                                 {"x", std::round(e->x * 1000) / 1000},
                                 {"y", std::round(e->y * 1000) / 1000}};
        if (e->late_s > 0) j["late_s"] = e->late_s;
        out += j.dump() + "\n";
    }
    return out;
}

}  // namespace persontrack::eval
