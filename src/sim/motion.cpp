// Scripts -> timed segments (walk legs, auto turns, poses) and the joint angles of each pose.
#include "persontrack/sim/motion.h"

#include <algorithm>
#include <cmath>

#include "persontrack/sim/geometry.h"

namespace persontrack::sim {

namespace {

constexpr double kTurnRate = 2.5;     // rad/s for turns between walk legs
constexpr double kPickTime = 1.6;     // s to bend, grab/release, straighten
constexpr double kJumpTime = 0.8;     // s per jump
constexpr double kPlaceReach = 0.45;  // m in front of the pelvis where a prop is put down

double wrap_angle(double a) {
    while (a > kPi<double>) a -= 2 * kPi<double>;
    while (a < -kPi<double>) a += 2 * kPi<double>;
    return a;
}

double smoothstep(double x) {
    x = std::clamp(x, 0.0, 1.0);
    return x * x * (3 - 2 * x);
}

// 0 -> 1 over `ramp` seconds after t0, 1 -> 0 over `ramp` before t1.
double envelope(double t, double t0, double t1, double ramp) {
    const double r = std::min(ramp, 0.5 * (t1 - t0));
    return std::min(smoothstep((t - t0) / r), smoothstep((t1 - t) / r));
}

Joints stand_joints() {
    Joints j;
    for (int i = 0; i < 2; ++i) {
        j.knee_flex[i] = 0.04;
        j.shoulder_abd[i] = 0.07;
        j.elbow_flex[i] = 0.15;
    }
    return j;
}

Joints carry_arms(Joints j) {
    for (int i = 0; i < 2; ++i) {
        j.shoulder_flex[i] = 0.45;
        j.shoulder_abd[i] = 0.12;
        j.elbow_flex[i] = 1.1;
    }
    return j;
}

Joints blend(const Joints& a, const Joints& b, double w) {
    auto m = [w](double x, double y) { return x + (y - x) * w; };
    Joints j;
    for (int i = 0; i < 2; ++i) {
        j.hip_flex[i] = m(a.hip_flex[i], b.hip_flex[i]);
        j.hip_abd[i] = m(a.hip_abd[i], b.hip_abd[i]);
        j.knee_flex[i] = m(a.knee_flex[i], b.knee_flex[i]);
        j.shoulder_flex[i] = m(a.shoulder_flex[i], b.shoulder_flex[i]);
        j.shoulder_abd[i] = m(a.shoulder_abd[i], b.shoulder_abd[i]);
        j.elbow_flex[i] = m(a.elbow_flex[i], b.elbow_flex[i]);
    }
    j.torso_pitch = m(a.torso_pitch, b.torso_pitch);
    j.torso_roll = m(a.torso_roll, b.torso_roll);
    j.lift = m(a.lift, b.lift);
    return j;
}

Joints walk_joints(double height, double speed, double walked, bool carrying) {
    const double step = 0.40 * height * std::clamp(0.55 + 0.45 * speed / 1.3, 0.4, 1.2);
    const double phase = 2 * kPi<double> * walked / (2 * step);
    const double amp = 0.42 * step / (0.40 * height);
    Joints j = stand_joints();
    for (int i = 0; i < 2; ++i) {
        const double p = phase + (i ? kPi<double> : 0.0);
        j.hip_flex[i] = amp * std::sin(p);
        j.knee_flex[i] = 0.08 + 0.65 * amp * std::max(0.0, std::cos(p));  // swing leg bends
        j.shoulder_flex[i] = -0.8 * amp * std::sin(p);                    // arms oppose legs
        j.elbow_flex[i] = 0.3 + 0.15 * std::max(0.0, -std::sin(p));
    }
    j.torso_pitch = 0.04 * speed;
    return carrying ? carry_arms(j) : j;
}

Joints crouch_joints() {  // squatting to tie shoes
    Joints j;
    for (int i = 0; i < 2; ++i) {
        j.hip_flex[i] = 1.55;
        j.hip_abd[i] = 0.15;
        j.knee_flex[i] = 2.15;
        j.shoulder_flex[i] = 0.7;
        j.shoulder_abd[i] = 0.1;
        j.elbow_flex[i] = 0.5;
    }
    j.torso_pitch = 0.55;
    return j;
}

Joints sit_joints() {
    Joints j;
    for (int i = 0; i < 2; ++i) {
        j.hip_flex[i] = 1.57;
        j.hip_abd[i] = 0.08;
        j.knee_flex[i] = 1.57;
        j.shoulder_flex[i] = 0.35;
        j.shoulder_abd[i] = 0.1;
        j.elbow_flex[i] = 1.0;
    }
    j.torso_pitch = -0.05;
    return j;
}

Joints stretch_joints(const std::string& dir) {
    Joints j = stand_joints();
    auto arms = [&](double flex, double abd, double elbow) {
        for (int i = 0; i < 2; ++i) {
            j.shoulder_flex[i] = flex;
            j.shoulder_abd[i] = abd;
            j.elbow_flex[i] = elbow;
        }
    };
    if (dir == "up") {
        arms(3.0, 0.1, 0.05);
    } else if (dir == "out") {
        arms(0.0, 1.57, 0.0);
    } else if (dir == "left" || dir == "right") {
        arms(2.9, 0.15, 0.1);
        j.torso_roll = dir == "left" ? 0.45 : -0.45;
    } else if (dir == "forward") {
        arms(0.3, 0.05, 0.05);
        j.torso_pitch = 1.3;
        for (int i = 0; i < 2; ++i) j.hip_flex[i] = 0.1;
    } else if (dir == "back") {
        arms(2.8, 0.2, 0.05);
        j.torso_pitch = -0.3;
    }
    return j;
}

Joints jump_joints(double u) {  // u: 0..1 through one jump
    Joints prep;
    for (int i = 0; i < 2; ++i) {
        prep.hip_flex[i] = 0.7;
        prep.knee_flex[i] = 1.2;
        prep.shoulder_flex[i] = -0.6;
        prep.elbow_flex[i] = 0.3;
    }
    prep.torso_pitch = 0.35;
    Joints air = stand_joints();
    for (int i = 0; i < 2; ++i) {
        air.shoulder_flex[i] = 2.2;
        air.knee_flex[i] = 0.2;
    }
    if (u < 0.3) return blend(stand_joints(), prep, smoothstep(u / 0.3));
    if (u < 0.7) {
        const double v = (u - 0.3) / 0.4;
        Joints j = blend(prep, air, smoothstep(v * 3));
        j.lift = 4 * 0.28 * v * (1 - v);
        return j;
    }
    return blend(prep, stand_joints(), smoothstep((u - 0.7) / 0.3));
}

Joints jacks_joints(double t) {
    const double u = t - std::floor(t);  // one jack per second
    const double w = 0.5 - 0.5 * std::cos(2 * kPi<double> * u);
    Joints j = stand_joints();
    for (int i = 0; i < 2; ++i) {
        j.shoulder_abd[i] = 0.15 + 2.75 * w;
        j.elbow_flex[i] = 0.1;
        j.hip_abd[i] = 0.3 * w;
    }
    j.lift = 0.07 * std::abs(std::sin(2 * kPi<double> * u));
    return j;
}

Joints bend_joints(double b, bool carrying) {  // picking up / putting down
    Joints j = stand_joints();
    for (int i = 0; i < 2; ++i) {
        j.hip_flex[i] = 0.6 * b;
        j.knee_flex[i] = 1.0 * b;
        j.shoulder_flex[i] = 0.9 * b;
        j.elbow_flex[i] = 0.2;
    }
    j.torso_pitch = 0.9 * b;
    return carrying ? carry_arms(j) : j;
}

Segment base_segment(ActionKind k, double t0, double dur, P2 p, double h, double s, bool carrying) {
    Segment g;
    g.kind = k;
    g.t0 = t0;
    g.t1 = t0 + dur;
    g.p0 = g.p1 = p;
    g.h0 = g.h1 = h;
    g.s0 = s;
    g.carrying = carrying;
    return g;
}

// One person's script expanded into segments; the cursor (t, position, heading, walked
// distance, held prop) moves along as actions are appended.
struct ScriptCursor {
    const Scenario& sc;
    int person;
    PersonTimeline& pt;
    std::vector<PropEvent>& prop_events;
    double t = 0, h = 0, s = 0;
    P2 pos{0, 0};
    int held = -1;

    [[noreturn]] void fail(const Action& a, const std::string& why) const {
        throw ScenarioError(sc.source + ":" + std::to_string(a.line) + ":" +
                            std::to_string(a.column) + ": script: " + why);
    }
    Segment& append(ActionKind k, double dur) {
        pt.segments.push_back(base_segment(k, t, dur, pos, h, s, held >= 0));
        return pt.segments.back();
    }
    void turn_to(double target, double min_time) {
        const double d = wrap_angle(target - h);
        const double dur = std::max(min_time, std::abs(d) / kTurnRate);
        append(ActionKind::Turn, dur).h1 = h + d;
        t += dur;
        h = target;
    }
    void walk(const Action& a) {
        for (const P2& q : a.path) {
            const double dx = q[0] - pos[0], dy = q[1] - pos[1];
            const double len = std::hypot(dx, dy);
            if (len < 1e-6) continue;
            const double target = std::atan2(dy, dx);
            if (std::abs(wrap_angle(target - h)) > 0.35) turn_to(target, 0.2);
            h = target;
            Segment& g = append(ActionKind::Walk, len / a.speed);
            g.p1 = q;
            g.speed = a.speed;
            t = g.t1;
            s += len;
            pos = q;
        }
    }
    void pick_or_place(const Action& a) {
        int prop = -1;
        for (size_t k = 0; k < sc.props.size(); ++k)
            if (sc.props[k].name == a.prop) prop = int(k);
        if (prop < 0) fail(a, "unknown prop '" + a.prop + "'");
        if (a.kind == ActionKind::Pick && held >= 0) fail(a, "already holding a prop");
        if (a.kind == ActionKind::Place && held != prop)
            fail(a, "placing prop '" + a.prop + "' that is not held");
        Segment& g = append(a.kind, kPickTime);
        g.prop = prop;
        const double t1 = g.t1;
        PropEvent e;
        e.t = t + 0.5 * kPickTime;
        e.prop = prop;
        if (a.kind == ActionKind::Pick) {
            e.holder = person;
            held = prop;
        } else {
            e.at = {pos[0] + kPlaceReach * std::cos(h), pos[1] + kPlaceReach * std::sin(h)};
            held = -1;
        }
        prop_events.push_back(e);
        t = t1;
    }
    void act(const Action& a) {
        switch (a.kind) {
            case ActionKind::Walk:
                return walk(a);
            case ActionKind::Turn:
                return turn_to(deg2rad(a.heading_deg), 0.4);
            case ActionKind::Jump: {
                Segment& g = append(a.kind, a.count * kJumpTime);
                g.count = a.count;
                t = g.t1;
                return;
            }
            case ActionKind::Pick:
            case ActionKind::Place:
                return pick_or_place(a);
            case ActionKind::WaitUntil: {
                const double dur = std::max(0.0, a.duration - t);
                if (dur > 0) {
                    append(ActionKind::Stand, dur);
                    t += dur;
                }
                return;
            }
            case ActionKind::Sit: {
                const double dur = std::max(a.duration, 2.5);
                append(a.kind, dur);
                t += dur;
                return;
            }
            default: {
                Segment& g = append(a.kind, a.duration);
                g.direction = a.direction;
                t = g.t1;
                return;
            }
        }
    }
};

}  // namespace

Timeline build_timeline(const Scenario& sc) {
    Timeline tl;
    for (size_t pi = 0; pi < sc.persons.size(); ++pi) {
        const PersonSpec& spec = sc.persons[pi];
        PersonTimeline pt;
        pt.spec = &spec;
        ScriptCursor cur{sc, int(pi), pt, tl.prop_events};
        cur.t = spec.appear;
        cur.h = deg2rad(spec.heading_deg);
        cur.pos = spec.start;
        for (const Action& a : spec.script) cur.act(a);
        // After the script: stand where the script ended, forever.
        cur.append(ActionKind::Stand, 1e12);
        tl.persons.push_back(std::move(pt));
    }
    std::stable_sort(tl.prop_events.begin(), tl.prop_events.end(),
                     [](const PropEvent& a, const PropEvent& b) { return a.t < b.t; });
    return tl;
}

namespace {

// The segment the script is in at t; the last (the endless stand) once past them all.
const Segment& segment_at(const std::vector<Segment>& segments, double t) {
    for (const Segment& s : segments)
        if (t < s.t1) return s;
    return segments.back();
}

// Along the leg from p0 to p1 at the segment's speed, the gait phase from the distance walked.
void walk_step(const Segment& g, double t, double height, BodyState& st) {
    const double dt = t - g.t0, u = std::clamp(dt / (g.t1 - g.t0), 0.0, 1.0);
    st.x = g.p0[0] + (g.p1[0] - g.p0[0]) * u;
    st.y = g.p0[1] + (g.p1[1] - g.p0[1]) * u;
    st.joints = walk_joints(height, g.speed, g.s0 + dt * g.speed, g.carrying);
    st.pose = g.carrying ? "carry" : "walk";
}

// Heading eased from h0 to h1, the feet shuffling while it turns.
void turn_step(const Segment& g, double t, BodyState& st) {
    const double dt = t - g.t0, u = smoothstep(dt / (g.t1 - g.t0));
    st.heading = g.h0 + (g.h1 - g.h0) * u;
    st.joints = stand_joints();
    const double shuffle = 0.12 * std::sin(2 * kPi<double> * 2.0 * dt) * std::sin(kPi<double> * u);
    st.joints.hip_flex[0] = shuffle;
    st.joints.hip_flex[1] = -shuffle;
    if (g.carrying) st.joints = carry_arms(st.joints);
    st.pose = "turn";
}

// A stretch, or for "all" each of the five directions in turn over a fifth of the segment.
Joints stretch_at(const Segment& g, double t) {
    static const char* kAll[] = {"up", "out", "left", "right", "forward"};
    std::string dir = g.direction;
    double t0 = g.t0, t1 = g.t1;
    if (dir == "all") {
        const double part = (g.t1 - g.t0) / 5;
        const int k = std::clamp(int((t - g.t0) / part), 0, 4);
        dir = kAll[k];
        t0 = g.t0 + k * part;
        t1 = t0 + part;
    }
    return blend(stand_joints(), stretch_joints(dir), envelope(t, t0, t1, 0.6));
}

// Bend down and up; the prop changes hands at the bottom. Returns whether it is held now.
bool pick_step(const Segment& g, double t, BodyState& st) {
    const double u = std::clamp((t - g.t0) / (g.t1 - g.t0), 0.0, 1.0);
    const bool carrying = (g.kind == ActionKind::Pick) == (u >= 0.5);
    st.joints = bend_joints(std::sin(kPi<double> * u), carrying);
    st.pose = g.kind == ActionKind::Pick ? "pick" : "place";
    return carrying;
}

// The poses in place: blended in and out of standing over the segment.
void pose_step(const Segment& g, double t, BodyState& st) {
    const double dt = t - g.t0;
    switch (g.kind) {
        case ActionKind::Crouch:
            st.joints = blend(stand_joints(), crouch_joints(), envelope(t, g.t0, g.t1, 0.7));
            st.pose = "crouch";
            return;
        case ActionKind::Sit:
            st.joints = blend(stand_joints(), sit_joints(), envelope(t, g.t0, g.t1, 1.0));
            st.pose = "sit";
            return;
        case ActionKind::Jump:
            st.joints = jump_joints(std::fmod(dt, kJumpTime) / kJumpTime);
            st.pose = "jump";
            return;
        case ActionKind::JumpingJacks:
            st.joints = blend(stand_joints(), jacks_joints(dt), envelope(t, g.t0, g.t1, 0.3));
            st.pose = "jumping_jacks";
            return;
        case ActionKind::Stretch:
            st.joints = stretch_at(g, t);
            st.pose = "stretch";
            return;
        default:
            st.joints = g.carrying ? carry_arms(stand_joints()) : stand_joints();
            st.pose = "stand";
            return;
    }
}

}  // namespace

BodyState person_state(const PersonTimeline& person, double t) {
    BodyState st;
    const PersonSpec& spec = *person.spec;
    if (t < spec.appear || t >= spec.vanish || person.segments.empty()) return st;
    const Segment& g = segment_at(person.segments, t);
    st.present = true;
    st.x = g.p0[0];
    st.y = g.p0[1];
    st.heading = g.h0;
    bool carrying = g.carrying;
    switch (g.kind) {
        case ActionKind::Walk:
            walk_step(g, t, spec.height, st);
            break;
        case ActionKind::Turn:
            turn_step(g, t, st);
            break;
        case ActionKind::Pick:
        case ActionKind::Place:
            carrying = pick_step(g, t, st);
            break;
        default:
            pose_step(g, t, st);
            break;
    }
    if (carrying) st.carrying = g.prop;  // resolved against prop events by the caller
    return st;
}

PropState prop_state(const Scenario& sc, const Timeline& tl, int prop, double t) {
    PropState s;
    s.at = sc.props[size_t(prop)].at;
    for (const PropEvent& e : tl.prop_events) {
        if (e.t > t) break;
        if (e.prop != prop) continue;
        s.holder = e.holder;
        if (e.holder < 0) s.at = e.at;
    }
    return s;
}

MoverState mover_state(const MoverSpec& m, double t) {
    MoverState s;
    if (m.kind == "door") {
        s.x = m.hinge[0];
        s.y = m.hinge[1];
        double w = 0;
        if (t >= m.start_time) {
            w = 0.5 - 0.5 * std::cos(2 * kPi<double> * (t - m.start_time) / m.period);
            s.moving = true;
        }
        s.heading = deg2rad(m.closed_deg + (m.open_deg - m.closed_deg) * w);
        return s;
    }
    s.x = m.path[0][0];
    s.y = m.path[0][1];
    if (m.path.size() > 1)
        s.heading = std::atan2(m.path[1][1] - m.path[0][1], m.path[1][0] - m.path[0][0]);
    double left = std::max(0.0, t - m.start_time) * m.speed;
    for (size_t i = 1; i < m.path.size(); ++i) {
        const double dx = m.path[i][0] - m.path[i - 1][0], dy = m.path[i][1] - m.path[i - 1][1];
        const double len = std::hypot(dx, dy);
        if (len < 1e-9) continue;
        s.heading = std::atan2(dy, dx);
        if (left <= len) {
            s.x = m.path[i - 1][0] + dx * left / len;
            s.y = m.path[i - 1][1] + dy * left / len;
            s.moving = t > m.start_time;
            return s;
        }
        left -= len;
        s.x = m.path[i][0];
        s.y = m.path[i][1];
    }
    return s;
}

}  // namespace persontrack::sim
