// The generator's persons and movers: bodies from children to tall adults, walkers, runners,
// long standers (also through start-up), sitters, groups side by side, crossing pairs, persons
// entering and leaving through doorways; carts, chairs and doors.
#include <algorithm>
#include <cmath>

#include "persontrack/numeric.h"
#include "persontrack/sim/motion.h"
#include "random_draw.h"

namespace persontrack::sim::gen {
namespace {

using namespace random_limits;

struct People {
    Draw& d;
    Scenario& sc;
    const FreeSpace& space;
    RandomFacts& facts;
    double T;  // scene duration
    int next_id = 1;
};

PersonSpec body(People& g) {
    Draw& d = g.d;
    PersonSpec p;
    p.id = g.next_id++;
    const bool child = d.chance(0.15);
    p.height = Draw::r3(child ? d.uniform(kMinPersonHeight, kChildHeight)
                              : d.normal(1.72, 0.1, 1.45, kMaxPersonHeight));
    p.build = Draw::r3(child ? d.uniform(kMinBuild, 0.9) : d.uniform(0.8, kMaxBuild));
    if (child) ++g.facts.children;
    static const std::vector<std::string> shirts = {"cotton_light", "cotton_dark", "denim",
                                                    "leather"};
    static const std::vector<std::string> trousers = {"denim", "cotton_dark", "cotton_light"};
    p.shirt = d.pick(shirts);
    p.trousers = d.pick(trousers);
    p.hair = d.chance(0.9) ? "hair" : "skin";
    return p;
}

// Walking speed: 15 % run (2.2-3.5 m/s), 10 % stroll (0.3-0.8), the rest walk (0.6-2.0).
double speed(People& g) {
    Draw& d = g.d;
    const double u = d.rng.uniform();
    if (u < 0.15) {
        ++g.facts.runners;
        return Draw::r3(d.uniform(kRunSpeed, kMaxSpeed));
    }
    if (u < 0.25) return Draw::r3(d.uniform(0.3, 0.8));
    return Draw::r3(d.normal(1.3, 0.25, 0.6, 2.0));
}

Action walk(std::vector<P2> path, double v) {
    Action a;
    a.kind = ActionKind::Walk;
    a.path = std::move(path);
    a.speed = v;
    return a;
}

Action timed(ActionKind kind, double s) {
    Action a;
    a.kind = kind;
    a.duration = Draw::r3(s);
    return a;
}

double length(P2 a, P2 b) { return std::hypot(b[0] - a[0], b[1] - a[1]); }

// A free point reachable from `from` in a straight line, 1.5-12 m away; false if none.
bool next_point(People& g, P2 from, P2& to) {
    for (int k = 0; k < 40; ++k) {
        P2 q;
        if (!g.space.random_free(g.d, q, 10)) continue;
        const double len = length(from, q);
        if (len < 1.5) continue;
        if (len > 12)
            q = {Draw::r3(from[0] + (q[0] - from[0]) * 12 / len),
                 Draw::r3(from[1] + (q[1] - from[1]) * 12 / len)};
        if (g.space.free(q) && g.space.segment_free(from, q)) {
            to = q;
            return true;
        }
    }
    return false;
}

// Walk legs with pauses (and now and then a sit) from `pos` until about `until` seconds
// after `t`; returns the last position.
P2 wander(People& g, PersonSpec& p, P2 pos, double t, double until, double v) {
    Draw& d = g.d;
    while (t < until) {
        P2 q;
        std::vector<P2> legs;
        double len = 0;
        for (int k = d.integer(1, 4); k > 0 && next_point(g, pos, q); --k) {
            len += length(pos, q);
            legs.push_back(q);
            pos = q;
        }
        if (!legs.empty()) {
            p.script.push_back(walk(legs, v));
            t += len / v + 0.3 * double(legs.size());
        }
        const double pause = legs.empty() ? until - t + 1 : d.uniform(0.5, 5);
        if (!legs.empty() && d.chance(0.1)) {
            p.script.push_back(timed(ActionKind::Sit, d.uniform(3, 10)));
            ++g.facts.sits;
            t += p.script.back().duration;
        } else {
            p.script.push_back(timed(ActionKind::Stand, std::min(pause, kMaxStand)));
            t += p.script.back().duration;
        }
    }
    return pos;
}

// When the script's last walk ends, by the simulator's own timeline. (The usual mix takes the
// timeline's last segment, which lasts to the scene's end, so its leavers stay in the corridor;
// kept so its scenes keep their bytes. `last_walk`: the end of the last walk itself.)
double script_end(const Scenario& sc, const PersonSpec& p, bool last_walk = false) {
    Scenario one = sc;
    one.persons = {p};
    one.props.clear();
    const Timeline tl = build_timeline(one);
    if (tl.persons.empty() || tl.persons[0].segments.empty()) return p.appear;
    const auto& segs = tl.persons[0].segments;
    if (last_walk)
        for (auto it = segs.rbegin(); it != segs.rend(); ++it)
            if (it->kind == ActionKind::Walk) return it->t1;
    return segs.back().t1;
}

P2 beyond(const Scenario& sc, const Doorway& dw, double off) {  // off < 0: inside the room
    const double L = sc.room.size[0], W = sc.room.size[1];
    switch (dw.wall) {
        case Wall::South:
            return {dw.at, -off};
        case Wall::North:
            return {dw.at, W + off};
        case Wall::West:
            return {-off, dw.at};
        case Wall::East:
            return {L + off, dw.at};
    }
    return {0, 0};
}

void wanderer(People& g) {
    PersonSpec p = body(g);
    if (!g.space.random_free(g.d, p.start)) return;
    p.heading_deg = Draw::r3(g.d.uniform(-180, 180));
    wander(g, p, p.start, 0, g.T, speed(g));
    g.sc.persons.push_back(p);
}

// Stands still from start-up (through the background's calibration) for 5-60 s, then walks.
void stander(People& g, double stand_min) {
    PersonSpec p = body(g);
    if (!g.space.random_free(g.d, p.start)) return;
    p.heading_deg = Draw::r3(g.d.uniform(-180, 180));
    const double s = g.d.uniform(std::min(stand_min, g.T), std::min(kMaxStand, g.T));
    p.script.push_back(timed(ActionKind::Stand, s));
    ++g.facts.standers;
    if (s < g.T - 2) wander(g, p, p.start, s, g.T, speed(g));
    g.sc.persons.push_back(p);
}

// Walks in to a free spot and sits for a long while.
void sitter(People& g) {
    PersonSpec p = body(g);
    if (!g.space.random_free(g.d, p.start)) return;
    P2 seat;
    double t = 0;
    if (next_point(g, p.start, seat)) {
        const double v = Draw::r3(g.d.uniform(0.8, 1.4));
        p.script.push_back(walk({seat}, v));
        t = length(p.start, seat) / v;
    } else {
        seat = p.start;
    }
    p.script.push_back(timed(ActionKind::Sit, g.d.uniform(8, 30)));
    ++g.facts.sits;
    wander(g, p, seat, t + p.script.back().duration, g.T, speed(g));
    g.sc.persons.push_back(p);
}

// Appears in the corridor behind a doorway, walks in; `leave_chance` of them (half in the usual
// mix) leave through a doorway (`vanish_out`: and are gone once out of it).
void walk_in(People& g, double leave_chance = 0.5, bool vanish_out = false) {
    const auto& doors = g.sc.room.doorways;
    if (doors.empty()) return wanderer(g);
    Draw& d = g.d;
    const Doorway& in = doors[size_t(d.integer(0, int(doors.size()) - 1))];
    PersonSpec p = body(g);
    p.appear = Draw::r3(d.uniform(0.5, std::max(1.0, g.T - 10)));
    P2 o = beyond(g.sc, in, 0.5 * g.sc.room.corridor_depth), i = beyond(g.sc, in, -0.8);
    p.start = {Draw::r3(o[0]), Draw::r3(o[1])};
    i = {Draw::r3(i[0]), Draw::r3(i[1])};
    p.heading_deg = Draw::r3(std::atan2(i[1] - o[1], i[0] - o[0]) * 180 / kPi<double>);
    const double v = speed(g);
    p.script.push_back(walk({i}, v));
    ++g.facts.walk_ins;
    const bool leave = d.chance(leave_chance);
    const double stay_until = leave ? p.appear + 0.6 * (g.T - p.appear) : g.T;
    const P2 last = wander(g, p, i, p.appear + length(o, i) / v, stay_until, v);
    if (leave) {
        const Doorway& out = doors[size_t(d.integer(0, int(doors.size()) - 1))];
        const P2 oi = beyond(g.sc, out, -0.8),
                 oo = beyond(g.sc, out, 0.5 * g.sc.room.corridor_depth);
        if (g.space.segment_free(last, oi)) {
            p.script.push_back(
                walk({{Draw::r3(oi[0]), Draw::r3(oi[1])}, {Draw::r3(oo[0]), Draw::r3(oo[1])}}, v));
            const double end = script_end(g.sc, p, vanish_out);
            if (end < g.T - 0.5) p.vanish = Draw::r3(end + 0.3);
        }
    }
    g.sc.persons.push_back(p);
}

// 2-4 persons side by side, 0.5-0.8 m apart, walking the same straight line back and forth.
bool group(People& g, int n) {
    Draw& d = g.d;
    for (int tries = 0; tries < 40; ++tries) {
        P2 a;
        if (!g.space.random_free(d, a)) continue;
        const double dir = d.uniform(-kPi<double>, kPi<double>), len = d.uniform(4, 15);
        const double gap = d.uniform(kMinGroupGap, kMaxGroupGap);
        const double ux = std::cos(dir), uy = std::sin(dir);
        std::vector<P2> from, to;
        bool ok = true;
        for (int k = 0; k < n && ok; ++k) {
            const double off = (k - 0.5 * (n - 1)) * gap;
            const P2 s{Draw::r3(a[0] - uy * off), Draw::r3(a[1] + ux * off)};
            const P2 e{Draw::r3(s[0] + ux * len), Draw::r3(s[1] + uy * len)};
            ok = g.space.free(s) && g.space.free(e) && g.space.segment_free(s, e);
            from.push_back(s);
            to.push_back(e);
        }
        if (!ok) continue;
        const double v = Draw::r3(d.uniform(0.7, 1.6)), pause = d.uniform(0.5, 4);
        for (int k = 0; k < n; ++k) {
            PersonSpec p = body(g);
            p.start = from[size_t(k)];
            p.heading_deg = Draw::r3(dir * 180 / kPi<double>);
            for (double t = 0; t < g.T; t += 2 * (len / v + pause + 1.3)) {
                p.script.push_back(walk({to[size_t(k)]}, v));
                p.script.push_back(timed(ActionKind::Stand, pause));
                p.script.push_back(walk({from[size_t(k)]}, v));
                p.script.push_back(timed(ActionKind::Stand, pause));
            }
            g.sc.persons.push_back(p);
        }
        ++g.facts.groups;
        return true;
    }
    return false;
}

// Two persons whose straight paths cross at one point at the same moment.
bool crossing(People& g) {
    Draw& d = g.d;
    for (int tries = 0; tries < 40; ++tries) {
        P2 c;
        if (!g.space.random_free(d, c)) continue;
        const double dir0 = d.uniform(-kPi<double>, kPi<double>);
        const double dirs[2] = {dir0, dir0 + d.uniform(kPi<double> / 3, kPi<double>)};
        PersonSpec ps[2];
        double reach[2], v[2];
        P2 s[2], e[2];
        bool ok = true;
        for (int k = 0; k < 2 && ok; ++k) {
            const double half = d.uniform(3, 8), ux = std::cos(dirs[k]), uy = std::sin(dirs[k]);
            s[k] = {Draw::r3(c[0] - ux * half), Draw::r3(c[1] - uy * half)};
            e[k] = {Draw::r3(c[0] + ux * half), Draw::r3(c[1] + uy * half)};
            ok = g.space.free(s[k]) && g.space.free(e[k]) && g.space.segment_free(s[k], e[k]);
            v[k] = Draw::r3(d.uniform(0.8, 2.0));
            reach[k] = half / v[k];
        }
        if (!ok) continue;
        const double meet = std::max(reach[0], reach[1]) + d.uniform(1, std::max(1.5, g.T / 3));
        for (int k = 0; k < 2; ++k) {
            ps[k] = body(g);
            ps[k].start = s[k];
            ps[k].heading_deg = Draw::r3(dirs[k] * 180 / kPi<double>);
            ps[k].script.push_back(timed(ActionKind::Stand, std::max(0.2, meet - reach[k])));
            ps[k].script.push_back(walk({e[k]}, v[k]));
            g.sc.persons.push_back(ps[k]);
        }
        ++g.facts.crossings;
        return true;
    }
    return false;
}

}  // namespace

void draw_persons(Draw& d, Scenario& sc, const FreeSpace& space, RandomFacts& facts,
                  Traffic traffic) {
    People g{d, sc, space, facts, sc.duration};
    const bool empty = d.chance(0.05);  // an empty scene: nobody may be confirmed
    const bool doorways = traffic == Traffic::Doorways && !sc.room.doorways.empty();
    if (empty && !doorways) return;
    const double area = sc.room.size[0] * sc.room.size[1];
    const int cap = std::clamp(int(area / 8), kMinPersons, kMaxPersons);  // 8 m2 per person
    const double u = std::pow(d.rng.uniform(), 2.5);                      // mostly few
    const int n = std::min(cap, kMinPersons + int(u * (kMaxPersons - kMinPersons + 1)));
    if (doorways) {  // 4-10 walk-ins, 80 % of them leaving again: traffic through the doorways
        const int walkers = std::clamp(n, 4, 10);
        for (int k = 0; k < walkers; ++k) walk_in(g, 0.8, true);
        return;
    }
    if (sc.duration >= kLongDuration) stander(g, 40);  // the long stander of a long scene
    while (int(sc.persons.size()) < n) {
        const int left = n - int(sc.persons.size());
        const double r = d.rng.uniform();
        const size_t before = sc.persons.size();
        if (r < 0.12)
            stander(g, 5);
        else if (r < 0.22)
            sitter(g);
        else if (r < 0.42)
            walk_in(g);
        else if (r < 0.57 && left >= kMinGroup)
            group(g, d.integer(kMinGroup, std::min(kMaxGroup, left)));
        else if (r < 0.67 && left >= 2)
            crossing(g);
        else
            wanderer(g);
        if (sc.persons.size() == before) {  // no room for it: a plain walker instead
            wanderer(g);
            if (sc.persons.size() == before) break;
        }
    }
}

void draw_movers(Draw& d, Scenario& sc, const FreeSpace& space) {
    int id = 101;
    const double L = sc.room.size[0], W = sc.room.size[1];
    for (const Doorway& dw : sc.room.doorways) {
        if (dw.width > 1.4 || !d.chance(0.3)) continue;
        MoverSpec m;
        m.id = id++;
        m.kind = "door";
        m.width = Draw::r3(dw.width - 0.05);
        m.door_height = Draw::r3(std::min(dw.height - 0.05, 2.0));
        const double h = dw.at - 0.5 * dw.width, swing = Draw::r3(d.uniform(70, 100));
        if (dw.wall == Wall::North) m.hinge = {h, W}, m.closed_deg = 0, m.open_deg = -swing;
        if (dw.wall == Wall::South) m.hinge = {h, 0}, m.closed_deg = 0, m.open_deg = swing;
        if (dw.wall == Wall::West) m.hinge = {0, h}, m.closed_deg = 90, m.open_deg = 90 - swing;
        if (dw.wall == Wall::East) m.hinge = {L, h}, m.closed_deg = 90, m.open_deg = 90 + swing;
        m.hinge = {Draw::r3(m.hinge[0]), Draw::r3(m.hinge[1])};
        m.period = Draw::r3(d.uniform(4, 10));
        m.material = "door";
        sc.movers.push_back(m);
    }
    const int rolling = d.chance(0.5) ? d.integer(1, 3) : 0;
    for (int k = 0; k < rolling; ++k) {
        P2 a, b;
        if (!space.random_free(d, a) || !space.random_free(d, b) || !space.segment_free(a, b))
            continue;
        MoverSpec m;
        m.id = id++;
        m.kind = d.chance(0.6) ? "cart" : "chair";
        if (m.kind == "chair") {  // a chair rolls a short way
            const double len = std::max(0.1, length(a, b));
            const double f = std::min(1.0, d.uniform(0.5, 1.5) / len);
            b = {Draw::r3(a[0] + f * (b[0] - a[0])), Draw::r3(a[1] + f * (b[1] - a[1]))};
        }
        m.path = {a, b};
        m.speed = Draw::r3(m.kind == "cart" ? d.uniform(0.5, 1.5) : d.uniform(0.2, 0.5));
        m.start_time = Draw::r3(d.uniform(0, 0.5 * sc.duration));
        m.material = m.kind == "cart" ? "metal" : "plastic";
        sc.movers.push_back(m);
    }
}

}  // namespace persontrack::sim::gen
