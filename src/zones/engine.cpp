// Zone events and counters from tracks (engine.h).
#include "persontrack/zones/engine.h"

#include <algorithm>

#include "persontrack/zones/geometry.h"

namespace persontrack::zones {
namespace {

bool in_band(const Zone& z, double height) { return height >= z.z_min && height <= z.z_max; }

// Inside the polygon and the height band, by how much (negative: outside by how much).
double depth(const Zone& z, const TrackPoint& t) {
    double d = polygon_signed_distance(z.points, {t.x, t.y});
    d = std::min(d, t.z - z.z_min);
    return std::min(d, z.z_max - t.z);
}

ZoneEvent event_of(size_t zone, const char* what, const char* how, int64_t id, double time_s,
                   Point2 at) {
    ZoneEvent e;
    e.zone = zone;
    e.event = what;
    e.how = how;
    e.track = id;
    e.time_s = time_s;
    e.x = at.x;
    e.y = at.y;
    return e;
}

void count(ZoneState& s, size_t zone, const ZoneEvent& e) {
    if (e.how != "crossed") return;  // births and losses are not entries or exits
    for (auto* c : {&s.interval[zone], &s.total[zone]}) {
        ++(e.event == "enter" || e.event == "in" ? c->entries : c->exits);
        if (e.dwell_s >= 0) {
            ++c->visits;
            c->dwell_sum_s += e.dwell_s;
        }
    }
}

ZoneEvent exit_event(size_t zone, const char* how, int64_t id, double entered, double time_s,
                     Point2 at) {
    ZoneEvent e = event_of(zone, "exit", how, id, time_s, at);
    e.dwell_s = std::max(0.0, time_s - entered);
    return e;
}

void update_count_zone(const ZoneSet& zs, size_t zi, ZoneTrackState& st, double time_s,
                       const std::vector<TrackPoint>& tracks, std::vector<ZoneEvent>& out) {
    const double half = zs.hysteresis_m / 2;
    for (const auto& t : tracks) {
        if (!t.seen) continue;  // a predicted place moves nobody in or out
        const double d = depth(zs.zones[zi], t);
        auto it = st.inside.find(t.id);
        if (it == st.inside.end() && d >= half) {
            const bool crossed = st.outside.erase(t.id) > 0;
            out.push_back(
                event_of(zi, "enter", crossed ? "crossed" : "born", t.id, time_s, {t.x, t.y}));
            st.inside[t.id] = Visit{time_s, {t.x, t.y}};
        } else if (d <= -half) {
            if (it != st.inside.end()) {
                out.push_back(
                    exit_event(zi, "crossed", t.id, it->second.entered_s, time_s, {t.x, t.y}));
                st.inside.erase(it);
            }
            st.outside.insert(t.id);
        } else if (it != st.inside.end()) {
            it->second.at = {t.x, t.y};
        }
    }
}

void update_line(const ZoneSet& zs, size_t zi, ZoneTrackState& st, double time_s,
                 const std::vector<TrackPoint>& tracks, std::vector<ZoneEvent>& out) {
    const Zone& z = zs.zones[zi];
    for (const auto& t : tracks) {
        if (!t.seen || !in_band(z, t.z)) continue;
        const Point2 p{t.x, t.y};
        const double d = polyline_signed_distance(z.points, p);
        if (std::abs(d) < zs.hysteresis_m / 2) continue;  // on the line: no side yet
        const int side = d > 0 ? 1 : -1;
        auto it = st.sides.find(t.id);
        if (it != st.sides.end() && it->second.side != side &&
            crosses_polyline(z.points, it->second.anchor, p))  // not around an end
            out.push_back(event_of(zi, side > 0 ? "in" : "out", "crossed", t.id, time_s, p));
        st.sides[t.id] = LineSide{side, p};
    }
}

// Tracks no longer listed: their visits end ("lost"), their line sides are forgotten.
void end_tracks(size_t zi, ZoneTrackState& st, const std::set<int64_t>& now, double time_s,
                std::vector<ZoneEvent>& out) {
    for (auto it = st.inside.begin(); it != st.inside.end();) {
        if (now.count(it->first)) {
            ++it;
            continue;
        }
        const Visit& v = it->second;
        out.push_back(exit_event(zi, "lost", it->first, v.entered_s, time_s, v.at));
        it = st.inside.erase(it);
    }
    for (auto it = st.outside.begin(); it != st.outside.end();)
        it = now.count(*it) ? std::next(it) : st.outside.erase(it);
    for (auto it = st.sides.begin(); it != st.sides.end();)
        it = now.count(it->first) ? std::next(it) : st.sides.erase(it);
}

}  // namespace

const char* to_string(ZoneKind kind) {
    switch (kind) {
        case ZoneKind::Count:
            return "count";
        case ZoneKind::Line:
            return "line";
        case ZoneKind::Exclude:
            return "exclude";
    }
    return "count";
}

ZoneState make_state(const ZoneSet& zones) {
    ZoneState s;
    s.per_zone.resize(zones.zones.size());
    s.interval.resize(zones.zones.size());
    s.total.resize(zones.zones.size());
    return s;
}

std::vector<bool> reported(const ZoneSet& zones, ZoneState& state,
                           const std::vector<TrackPoint>& tracks) {
    std::vector<bool> out(tracks.size(), true);
    std::set<int64_t> known;
    for (size_t i = 0; i < tracks.size(); ++i) {
        const TrackPoint& t = tracks[i];
        known.insert(t.id);
        bool inside = false;
        for (const auto& z : zones.zones)
            if (z.kind == ZoneKind::Exclude && depth(z, t) >= 0) inside = true;
        if (inside && !state.known.count(t.id)) state.excluded.insert(t.id);  // born there
        out[i] = !inside && !state.excluded.count(t.id);
    }
    state.known = std::move(known);
    return out;
}

std::vector<ZoneEvent> update(const ZoneSet& zones, ZoneState& state, double time_s,
                              const std::vector<TrackPoint>& tracks) {
    std::vector<ZoneEvent> out;
    std::set<int64_t> now;
    for (const auto& t : tracks) now.insert(t.id);
    for (size_t zi = 0; zi < zones.zones.size(); ++zi) {
        ZoneTrackState& st = state.per_zone[zi];
        const size_t first = out.size();
        end_tracks(zi, st, now, time_s, out);
        if (zones.zones[zi].kind == ZoneKind::Count)
            update_count_zone(zones, zi, st, time_s, tracks, out);
        else if (zones.zones[zi].kind == ZoneKind::Line)
            update_line(zones, zi, st, time_s, tracks, out);
        for (size_t k = first; k < out.size(); ++k) count(state, zi, out[k]);
    }
    return out;
}

int64_t occupancy(const ZoneState& state, size_t zone) {
    return static_cast<int64_t>(state.per_zone[zone].inside.size());
}

void next_interval(ZoneState& state) {
    std::fill(state.interval.begin(), state.interval.end(), ZoneCounts{});
}

}  // namespace persontrack::zones
