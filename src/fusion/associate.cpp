// One fusion cycle: sensor tracks predicted to now, kept on their fused track while close,
// joined to the nearest fused track within the gates, or made a new fused track.
#include <algorithm>
#include <cmath>
#include <set>

#include "persontrack/fusion/fusion.h"

namespace persontrack::fusion {
namespace {

struct Obs {
    SensorState* sensor = nullptr;
    SensorTrack t;   // in the site frame, predicted to the cycle's time
    int fused = -1;  // index into Fusion::tracks
};

double dist(double ax, double ay, double bx, double by) { return std::hypot(ax - bx, ay - by); }

std::vector<Obs> observations(Fusion& f, double now_s) {
    std::vector<Obs> obs;
    for (auto& [key, s] : f.sensors) {
        if (s.gone || s.last_rx_s < 0) continue;
        const double age = now_s - s.latest_time_s;
        if (age > f.p.max_age_s) continue;  // a stalled sensor's old frame is not now
        const double dt = std::clamp(age, 0.0, f.p.max_age_s);
        for (const auto& t : s.latest.tracks) {
            if (!t.confirmed) continue;  // coasting: the sensor does not see it now
            Obs o{&s, t, -1};
            o.t.x += t.vx * dt;
            o.t.y += t.vy * dt;
            obs.push_back(o);
        }
    }
    return obs;
}

// The fused tracks a sensor already feeds this cycle: one sensor track per fused track.
using Claims = std::vector<std::set<const SensorState*>>;

void keep_links(Fusion& f, std::vector<Obs>& obs, Claims& claims) {
    for (auto& o : obs) {
        auto& links = o.sensor->links;
        const auto it = links.find(o.t.id);
        if (it == links.end()) continue;
        int idx = -1;
        for (size_t j = 0; j < f.tracks.size(); ++j)
            if (f.tracks[j].id == it->second) idx = int(j);
        const bool ok =
            idx >= 0 && !claims[size_t(idx)].count(o.sensor) &&
            dist(o.t.x, o.t.y, f.tracks[size_t(idx)].x, f.tracks[size_t(idx)].y) <= f.p.keep_m;
        if (!ok) {
            links.erase(it);
            continue;
        }
        o.fused = idx;
        claims[size_t(idx)].insert(o.sensor);
    }
}

bool gates(const FuseParams& p, const Obs& o, const FusedTrack& t, double now_s, double& d) {
    const double unseen = std::max(0.0, now_s - t.seen_s);
    const double gate = std::min(p.gate_m + p.coast_gate_mps * unseen, 3.0);
    d = dist(o.t.x, o.t.y, t.x, t.y);
    return d <= gate && dist(o.t.vx, o.t.vy, t.vx, t.vy) <= p.gate_speed + 0.5 * unseen;
}

// Unlinked sensor tracks to the nearest free fused track within the gates, closest pairs first.
void join_nearest(Fusion& f, std::vector<Obs>& obs, Claims& claims, double now_s) {
    struct Pair {
        double d;
        size_t o, t;
    };
    std::vector<Pair> pairs;
    for (size_t i = 0; i < obs.size(); ++i) {
        if (obs[i].fused >= 0) continue;
        for (size_t j = 0; j < f.tracks.size(); ++j) {
            double d = 0;
            if (!claims[j].count(obs[i].sensor) && gates(f.p, obs[i], f.tracks[j], now_s, d))
                pairs.push_back({d, i, j});
        }
    }
    std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.d < b.d; });
    for (const auto& pr : pairs) {
        Obs& o = obs[pr.o];
        if (o.fused >= 0 || claims[pr.t].count(o.sensor)) continue;
        o.fused = int(pr.t);
        claims[pr.t].insert(o.sensor);
        o.sensor->links[o.t.id] = f.tracks[pr.t].id;
    }
}

// What is left is a person no fused track explains: a new one, which another sensor's new
// track of the same cycle may join.
void create_new(Fusion& f, std::vector<Obs>& obs, Claims& claims, double now_s) {
    const size_t first_new = f.tracks.size();
    for (auto& o : obs) {
        if (o.fused >= 0) continue;
        double best = f.p.gate_m;
        for (size_t j = first_new; j < f.tracks.size(); ++j) {
            const double d = dist(o.t.x, o.t.y, f.tracks[j].x, f.tracks[j].y);
            if (!claims[j].count(o.sensor) && d <= best) best = d, o.fused = int(j);
        }
        if (o.fused < 0) {
            FusedTrack t;
            t.id = f.next_id++;
            t.x = o.t.x, t.y = o.t.y, t.vx = o.t.vx, t.vy = o.t.vy;
            t.seen_s = t.updated_s = now_s;
            f.tracks.push_back(t);
            claims.emplace_back();
            o.fused = int(f.tracks.size() - 1);
        }
        claims[size_t(o.fused)].insert(o.sensor);
        o.sensor->links[o.t.id] = f.tracks[size_t(o.fused)].id;
    }
}

void predict(Fusion& f, double now_s) {
    for (auto& t : f.tracks) {
        const double dt = std::max(0.0, now_s - t.updated_s);
        t.x += t.vx * dt;
        t.y += t.vy * dt;
        t.updated_s = now_s;
    }
}

// A fused track is where its sensors see it, each weighted by its returns (a nearer, denser
// view is the better one); the box is the best-seen one's.
void update(Fusion& f, const std::vector<Obs>& obs, double now_s) {
    for (size_t j = 0; j < f.tracks.size(); ++j) {
        FusedTrack& t = f.tracks[j];
        double w = 0, x = 0, y = 0, z = 0, vx = 0, vy = 0;
        const Obs* best = nullptr;
        t.sources.clear();
        for (const auto& o : obs) {
            if (o.fused != int(j)) continue;
            const double wi = std::max(1, o.t.points);
            w += wi, x += wi * o.t.x, y += wi * o.t.y, z += wi * o.t.z;
            vx += wi * o.t.vx, vy += wi * o.t.vy;
            if (!best || o.t.points > best->t.points) best = &o;
            t.sources.push_back(o.sensor->serial);
        }
        ++t.age;
        if (!best) {
            t.confirmed = false;
            ++t.missed;
            continue;
        }
        std::sort(t.sources.begin(), t.sources.end());
        t.x = x / w, t.y = y / w, t.z = z / w, t.vx = vx / w, t.vy = vy / w;
        t.width = best->t.width, t.length = best->t.length, t.height = best->t.height;
        t.points = best->t.points;
        t.confirmed = true;
        t.missed = 0;
        t.seen_s = now_s;
    }
}

bool disjoint(const FusedTrack& a, const FusedTrack& b) {
    for (const auto& s : a.sources)
        if (std::find(b.sources.begin(), b.sources.end(), s) != b.sources.end()) return false;
    return true;
}

// Two fused tracks fed by different sensors that stay together are one person seen twice
// (both views found them before either joined the other): the younger id goes.
void merge(Fusion& f) {
    std::set<int64_t> dead;
    for (size_t i = 0; i < f.tracks.size(); ++i) {
        FusedTrack& a = f.tracks[i];
        for (size_t j = i + 1; j < f.tracks.size(); ++j) {
            FusedTrack& b = f.tracks[j];
            FusedTrack& older = a.id < b.id ? a : b;
            FusedTrack& younger = a.id < b.id ? b : a;
            const bool close = a.confirmed && b.confirmed && disjoint(a, b) &&
                               dist(a.x, a.y, b.x, b.y) < f.p.merge_m;
            int& n = older.near[younger.id];
            n = close ? n + 1 : 0;
            if (n < f.p.merge_cycles || dead.count(older.id) || dead.count(younger.id)) continue;
            dead.insert(younger.id);
            for (auto& [key, s] : f.sensors)
                for (auto& [local, fused] : s.links)
                    if (fused == younger.id) fused = older.id;
            older.sources.insert(older.sources.end(), younger.sources.begin(),
                                 younger.sources.end());
            std::sort(older.sources.begin(), older.sources.end());
        }
    }
    f.tracks.erase(std::remove_if(f.tracks.begin(), f.tracks.end(),
                                  [&](const FusedTrack& t) { return dead.count(t.id) > 0; }),
                   f.tracks.end());
}

void end_unseen(Fusion& f, double now_s) {
    std::set<int64_t> ended;
    for (const auto& t : f.tracks)
        if (now_s - t.seen_s > f.p.coast_s) ended.insert(t.id);
    if (ended.empty()) return;
    f.tracks.erase(std::remove_if(f.tracks.begin(), f.tracks.end(),
                                  [&](const FusedTrack& t) { return ended.count(t.id) > 0; }),
                   f.tracks.end());
    for (auto& [key, s] : f.sensors)
        for (auto it = s.links.begin(); it != s.links.end();)
            it = ended.count(it->second) ? s.links.erase(it) : std::next(it);
    for (auto& t : f.tracks)
        for (auto it = t.near.begin(); it != t.near.end();)
            it = ended.count(it->first) ? t.near.erase(it) : std::next(it);
}

}  // namespace

FusedFrame fuse(Fusion& f, double now_s) {
    predict(f, now_s);
    std::vector<Obs> obs = observations(f, now_s);
    Claims claims(f.tracks.size());
    keep_links(f, obs, claims);
    join_nearest(f, obs, claims, now_s);
    create_new(f, obs, claims, now_s);
    update(f, obs, now_s);
    merge(f);
    end_unseen(f, now_s);
    FusedFrame out;
    out.cycle = f.cycles++;
    out.time_s = now_s;
    out.tracks = f.tracks;
    for (auto& [key, s] : f.sensors) {
        if (!s.gone && s.last_rx_s >= 0) out.inputs.push_back({s.serial, s.latest.frame_id});
        s.fresh = false;
    }
    f.pending_since_s = -1;
    return out;
}

}  // namespace persontrack::fusion
