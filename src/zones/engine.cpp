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
    if (e.how == "born" || e.how == "lost") return;  // births and losses do not count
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

// A track not inside now clearly inside: entered (seen outside before, also before its id was
// lost and found again) or born there; a visit of its lost id goes on.
void enter(size_t zi, ZoneTrackState& st, const TrackPoint& t, double time_s,
           std::vector<ZoneEvent>& out) {
    const auto was = st.ended.find(t.id);
    const int place = was == st.ended.end() ? 0 : was->second.place;
    const bool crossed = st.outside.erase(t.id) > 0 || place < 0;
    out.push_back(event_of(zi, "enter", crossed ? "crossed" : "born", t.id, time_s, {t.x, t.y}));
    st.inside[t.id] = Visit{place > 0 ? was->second.visit.entered_s : time_s, {t.x, t.y}};
    if (was != st.ended.end()) st.ended.erase(was);
}

void update_count_zone(const ZoneSet& zs, size_t zi, ZoneTrackState& st, double time_s,
                       const std::vector<TrackPoint>& tracks, std::vector<ZoneEvent>& out) {
    const double half = zs.hysteresis_m / 2;
    for (const auto& t : tracks) {
        if (!t.seen) continue;  // a predicted place moves nobody in or out
        const double d = depth(zs.zones[zi], t);
        auto it = st.inside.find(t.id);
        if (it == st.inside.end() && d >= half) {
            enter(zi, st, t, time_s, out);
        } else if (d <= -half) {
            if (it != st.inside.end()) {
                out.push_back(
                    exit_event(zi, "crossed", t.id, it->second.entered_s, time_s, {t.x, t.y}));
                st.inside.erase(it);
            } else if (auto was = st.ended.find(t.id);
                       was != st.ended.end() && was->second.place > 0) {
                out.push_back(exit_event(zi, "unseen", t.id, was->second.visit.entered_s, time_s,
                                         {t.x, t.y}));
            }
            st.ended.erase(t.id);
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
        if (it == st.sides.end()) {  // new, or its lost id found again: the side it had then
            const auto was = st.ended.find(t.id);
            if (was != st.ended.end() && was->second.has_side)
                it = st.sides.emplace(t.id, was->second.side).first;
            if (was != st.ended.end()) st.ended.erase(was);
        }
        if (it != st.sides.end() && it->second.side != side &&
            crosses_polyline(z.points, it->second.anchor, p))  // not around an end
            out.push_back(event_of(zi, side > 0 ? "in" : "out", "crossed", t.id, time_s, p));
        st.sides[t.id] = LineSide{side, p};
    }
}

// The ended track's last place was predicted (coasting) on the other side of a line: it left
// the view across it (a doorway, out of range); its side is the predicted one.
void end_side(const Zone& z, double half, size_t zi, int64_t id, const LineSide& was,
              const TrackPoint* last, double time_s, EndedTrack& e, std::vector<ZoneEvent>& out) {
    e.has_side = true;
    e.side = was;
    if (!last || last->seen || !in_band(z, last->z)) return;
    const Point2 p{last->x, last->y};
    const double d = polyline_signed_distance(z.points, p);
    const int side = d > 0 ? 1 : -1;
    if (std::abs(d) < half || side == was.side || !crosses_polyline(z.points, was.anchor, p))
        return;
    e.held = true;
    e.held_event = event_of(zi, side > 0 ? "in" : "out", "coasted", id, time_s, p);
    e.held_side = LineSide{side, p};
}

// Held `coasted` crossings whose id did not come back within kHoldCoastedS are counted now.
void release_held(ZoneTrackState& st, double time_s, std::vector<ZoneEvent>& out) {
    for (auto& [id, e] : st.ended) {
        if (!e.held || time_s - e.ended_s < kHoldCoastedS - 1e-6) continue;  // 10 Hz sums
        e.held = false;
        e.held_event.late_s = time_s - e.held_event.time_s;
        out.push_back(e.held_event);
        if (e.held_event.event == "exit") {
            e.place = -1;  // it left: found again inside is a new entry
        } else {
            e.side = e.held_side;
        }
    }
}

// Tracks no longer listed: their visits end ("lost", or "coasted" out when the track's last,
// predicted, place was outside: it left unseen, e.g. through a doorway); what they were to the
// zone is kept kRememberEndedS for an id the tracker finds again.
void end_tracks(const ZoneSet& zs, size_t zi, ZoneTrackState& st, const std::set<int64_t>& now,
                const std::map<int64_t, TrackPoint>& last, double time_s,
                std::vector<ZoneEvent>& out) {
    const Zone& z = zs.zones[zi];
    const double half = zs.hysteresis_m / 2;
    auto last_of = [&](int64_t id) -> const TrackPoint* {
        const auto it = last.find(id);
        return it == last.end() || it->second.seen ? nullptr : &it->second;
    };
    for (auto it = st.inside.begin(); it != st.inside.end();) {
        if (now.count(it->first)) {
            ++it;
            continue;
        }
        const Visit& v = it->second;
        const TrackPoint* p = last_of(it->first);
        const bool left = p && depth(z, *p) <= -half;
        // The occupancy drops now (`lost`); a crossing out waits (release_held).
        out.push_back(exit_event(zi, "lost", it->first, v.entered_s, time_s, v.at));
        EndedTrack& e = st.ended[it->first];
        e.ended_s = time_s;
        e.place = 1;
        e.visit = v;
        e.held = left;
        if (left)
            e.held_event =
                exit_event(zi, "coasted", it->first, v.entered_s, time_s, Point2{p->x, p->y});
        it = st.inside.erase(it);
    }
    for (auto it = st.outside.begin(); it != st.outside.end();) {
        if (now.count(*it)) {
            ++it;
            continue;
        }
        EndedTrack& e = st.ended[*it];
        e.ended_s = time_s;
        e.place = -1;
        it = st.outside.erase(it);
    }
    for (auto it = st.sides.begin(); it != st.sides.end();) {
        if (now.count(it->first)) {
            ++it;
            continue;
        }
        EndedTrack& e = st.ended[it->first];
        e.ended_s = time_s;
        end_side(z, half, zi, it->first, it->second, last_of(it->first), time_s, e, out);
        it = st.sides.erase(it);
    }
    for (auto it = st.ended.begin(); it != st.ended.end();)
        it = time_s - it->second.ended_s > kRememberEndedS ? st.ended.erase(it) : std::next(it);
}

// A tentative track inside an exclude zone is no one to count (a confirmed one is filtered by
// reported()).
std::vector<TrackPoint> without_excluded_tentative(const ZoneSet& zones,
                                                   const std::vector<TrackPoint>& tracks) {
    std::vector<TrackPoint> out;
    out.reserve(tracks.size());
    for (const auto& t : tracks) {
        bool excluded = false;
        for (const auto& z : zones.zones)
            if (t.tentative && z.kind == ZoneKind::Exclude && depth(z, t) >= 0) excluded = true;
        if (!excluded) out.push_back(t);
    }
    return out;
}

// Tentative tracks the tracker dropped (or renamed when it revived a lost id): their places and
// waiting events go, with no `lost` and nothing remembered.
void forget_unconfirmed(ZoneState& state, const std::set<int64_t>& now) {
    for (int64_t id : state.tentative) {
        if (now.count(id)) continue;
        for (auto& st : state.per_zone) {
            st.inside.erase(id);
            st.outside.erase(id);
            st.sides.erase(id);
        }
        state.pending.erase(id);
    }
}

// Tracks confirmed now: the events they made while tentative are counted, in their own time.
std::vector<ZoneEvent> released(ZoneState& state, const std::vector<TrackPoint>& tracks,
                                double time_s) {
    std::vector<ZoneEvent> out;
    for (const auto& t : tracks) {
        const auto it = state.pending.find(t.id);
        if (t.tentative || it == state.pending.end()) continue;
        for (auto& e : it->second) {
            e.late_s = time_s - e.time_s;
            count(state, e.zone, e);
            out.push_back(std::move(e));
        }
        state.pending.erase(it);
    }
    return out;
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
                              const std::vector<TrackPoint>& listed) {
    const std::vector<TrackPoint> tracks = without_excluded_tentative(zones, listed);
    std::set<int64_t> now, tentative;
    for (const auto& t : tracks) {
        now.insert(t.id);
        if (t.tentative) tentative.insert(t.id);
    }
    forget_unconfirmed(state, now);
    std::vector<ZoneEvent> out = released(state, tracks, time_s);
    for (size_t zi = 0; zi < zones.zones.size(); ++zi) {
        ZoneTrackState& st = state.per_zone[zi];
        std::vector<ZoneEvent> events;
        end_tracks(zones, zi, st, now, state.last, time_s, events);
        release_held(st, time_s, events);
        if (zones.zones[zi].kind == ZoneKind::Count)
            update_count_zone(zones, zi, st, time_s, tracks, events);
        else if (zones.zones[zi].kind == ZoneKind::Line)
            update_line(zones, zi, st, time_s, tracks, events);
        for (auto& e : events) {
            if (tentative.count(e.track)) {
                state.pending[e.track].push_back(std::move(e));
                continue;
            }
            count(state, zi, e);
            out.push_back(std::move(e));
        }
    }
    state.tentative = std::move(tentative);
    state.last.clear();
    for (const auto& t : tracks) state.last[t.id] = t;
    return out;
}

int64_t occupancy(const ZoneState& state, size_t zone) {
    int64_t n = 0;
    for (const auto& [id, visit] : state.per_zone[zone].inside) n += !state.tentative.count(id);
    return n;
}

void next_interval(ZoneState& state) {
    std::fill(state.interval.begin(), state.interval.end(), ZoneCounts{});
}

}  // namespace persontrack::zones
