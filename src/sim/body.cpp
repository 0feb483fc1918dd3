// Forward kinematics of the articulated person (capsule limbs, ellipsoid torso/head) and movers.
#include "persontrack/sim/body.h"

#include <algorithm>
#include <cmath>

namespace persontrack::sim {

namespace {

// Rotates v about the lateral axis so that "down" swings forward (+x) by a.
V3 swing_forward(V3 v, double a) {
    const double c = std::cos(a), s = std::sin(a);
    return {v.x() * c - v.z() * s, v.y(), v.x() * s + v.z() * c};
}
// Rotates v about the forward axis so that "down" swings out to side (+1 left, -1 right) by a.
V3 swing_out(V3 v, double a, double side) {
    const double c = std::cos(a), s = std::sin(a) * side;
    return {v.x(), v.y() * c - v.z() * s, v.y() * s + v.z() * c};
}

const V3 kDown{0, 0, -1};

// Local (person) frame -> room frame, and the local box around everything added.
struct Placer {
    Frame3 f;
    V3 origin;
    V3 lo, hi;
    std::vector<Primitive>* out;

    void add(Primitive p) {  // p in local coordinates
        V3 a, b;
        bounding_box(p, a, b);
        lo = lo.cwiseMin(a);
        hi = hi.cwiseMax(b);
        p.c = origin + f * p.c;
        p.b = origin + f * p.b;
        p.f = f * p.f;
        out->push_back(p);
    }
    TruthBox box(double heading) const {
        TruthBox t;
        t.centre = origin + f * ((lo + hi) * 0.5);
        t.length = hi.x() - lo.x();
        t.width = hi.y() - lo.y();
        t.height = hi.z() - lo.z();
        t.heading = heading;
        return t;
    }
};

}  // namespace

TruthBox add_person(const PersonSpec& spec, const BodyState& st, const MaterialIds& m,
                    const PropSpec* held, int held_material, uint32_t owner,
                    std::vector<Primitive>& out) {
    const double H = spec.height, B = spec.build;
    const Joints& j = st.joints;
    const double thigh = 0.245 * H, shin = 0.246 * H, foot_h = 0.039 * H;
    const double hip_hw = 0.055 * H * B, sh_hw = 0.118 * H * B, torso_len = 0.29 * H;
    const double upper_arm = 0.186 * H, forearm = 0.23 * H;
    const uint8_t shirt = uint8_t(m.shirt), trousers = uint8_t(m.trousers), skin = uint8_t(m.skin),
                  hair = uint8_t(m.hair), shoes = uint8_t(m.shoes);

    // Legs relative to the pelvis, then lift the pelvis so the lowest sole is on the floor.
    V3 hip[2], knee[2], ankle[2];
    double lowest = 1e9;
    for (int i = 0; i < 2; ++i) {
        const double side = i == 0 ? 1.0 : -1.0;
        hip[i] = {0, side * hip_hw, 0};
        const V3 out_dir = swing_out(kDown, j.hip_abd[i], side);
        knee[i] = hip[i] + swing_forward(out_dir, j.hip_flex[i]) * thigh;
        ankle[i] = knee[i] + swing_forward(out_dir, j.hip_flex[i] - j.knee_flex[i]) * shin;
        lowest = std::min(lowest, ankle[i].z() - foot_h);
    }
    const V3 pelvis{0, 0, -lowest + j.lift};

    Placer pl{yaw_frame(st.heading), V3{st.x, st.y, 0}, V3::Zero(), V3::Zero(), &out};
    const Frame3 ident = Frame3::Identity();
    for (int i = 0; i < 2; ++i) {
        const V3 h = pelvis + hip[i], k = pelvis + knee[i], a = pelvis + ankle[i];
        pl.add(make_capsule(h, k, 0.037 * H * B, trousers, owner));
        pl.add(make_capsule(k, a, 0.027 * H * B, trousers, owner));
        pl.add(make_box(a + V3{0.045 * H, 0, -0.5 * foot_h},
                        {0.075 * H, 0.028 * H * B, 0.5 * foot_h}, ident, shoes, owner));
    }
    pl.add(make_ellipsoid(pelvis + V3{0, 0, 0.02 * H}, {0.06 * H * B, 0.09 * H * B, 0.065 * H},
                          ident, trousers, owner));

    const Frame3 torso = ypr_frame(0, j.torso_pitch, -j.torso_roll);
    auto at = [&](const V3& l) -> V3 { return pelvis + torso * l; };
    pl.add(make_ellipsoid(at({0, 0, 0.155 * H}), {0.064 * H * B, 0.098 * H * B, 0.165 * H}, torso,
                          shirt, owner));
    // Safety-vest stripes: two flat bands standing ~1 cm proud of the torso, ~4 cm high where
    // they show, at chest and waist (real vests give a few retro-reflective pixels each).
    for (const double z : {0.09 * H, 0.21 * H}) {
        if (m.stripes < 0) break;
        const double dz = (z - 0.155 * H) / (0.165 * H), s = 1.06 * std::sqrt(1 - dz * dz);
        pl.add(make_ellipsoid(at({0, 0, z}), {0.064 * H * B * s, 0.098 * H * B * s, 0.03 * H},
                              torso, uint8_t(m.stripes), owner));
    }
    const V3 sh[2] = {at({0, sh_hw * 0.82, torso_len - 0.025 * H}),
                      at({0, -sh_hw * 0.82, torso_len - 0.025 * H})};
    pl.add(make_capsule(sh[0], sh[1], 0.035 * H * B, shirt, owner));
    // Head on a short neck.
    const V3 neck = at({0, 0, torso_len});
    pl.add(make_capsule(neck, at({0.005 * H, 0, torso_len + 0.04 * H}), 0.028 * H, skin, owner));
    const V3 head = at({0.008 * H, 0, torso_len + 0.04 * H + 0.062 * H});
    pl.add(make_ellipsoid(head, {0.057 * H, 0.047 * H, 0.064 * H}, torso, skin, owner));
    pl.add(make_ellipsoid(head + torso * V3{-0.008 * H, 0, 0.014 * H},
                          {0.055 * H, 0.048 * H, 0.054 * H}, torso, hair, owner));
    // Arms in the torso frame.
    for (int i = 0; i < 2; ++i) {
        const double side = i == 0 ? 1.0 : -1.0;
        const V3 out_dir = swing_out(kDown, j.shoulder_abd[i], side);
        const V3 u = torso * swing_forward(out_dir, j.shoulder_flex[i]);
        const V3 f = torso * swing_forward(out_dir, j.shoulder_flex[i] + j.elbow_flex[i]);
        const V3 elbow = sh[i] + u * upper_arm;
        pl.add(make_capsule(sh[i], elbow, 0.026 * H * B, shirt, owner));
        pl.add(make_capsule(elbow, elbow + f * forearm, 0.021 * H * B, skin, owner));
    }
    if (held) {
        const double l = held->size[0], w = held->size[1], h = held->size[2];
        const V3 c = pelvis + V3{0.14 * H + 0.5 * l, 0, 0.12 * H};
        pl.add(make_box(c, {0.5 * l, 0.5 * w, 0.5 * h}, ident, uint8_t(held_material), owner));
    }
    return pl.box(st.heading);
}

TruthBox add_mover(const MoverSpec& spec, const MoverState& st, int material, uint32_t owner,
                   std::vector<Primitive>& out) {
    const uint8_t mat = uint8_t(material);
    const Frame3 ident = Frame3::Identity();
    Placer pl{yaw_frame(st.heading), V3{st.x, st.y, 0}, V3::Zero(), V3::Zero(), &out};
    if (spec.kind == "door") {
        const double w = spec.width, h = spec.door_height;
        pl.add(make_box({0.5 * w, 0, 0.5 * h + 0.01}, {0.5 * w, 0.02, 0.5 * h}, ident, mat, owner));
        pl.add(make_cylinder({0.85 * w, -0.06, 1.0}, 0.012, 0.02, mat, owner));  // handle
    } else if (spec.kind == "chair") {
        pl.add(make_cylinder({0, 0, 0.03}, 0.32, 0.05, mat, owner));  // five-star base
        pl.add(make_cylinder({0, 0, 0.08}, 0.03, 0.34, mat, owner));  // gas lift
        pl.add(make_box({0, 0, 0.46}, {0.24, 0.24, 0.04}, ident, mat, owner));
        pl.add(make_box({-0.23, 0, 0.78}, {0.03, 0.22, 0.26}, ident, mat, owner));
    } else {  // cart: basket, shelf, posts, handle
        pl.add(make_box({0, 0, 0.68}, {0.45, 0.275, 0.2}, ident, mat, owner));
        pl.add(make_box({0, 0, 0.18}, {0.45, 0.275, 0.015}, ident, mat, owner));
        for (double sx : {-0.42, 0.42})
            for (double sy : {-0.25, 0.25}) {
                pl.add(make_capsule({sx, sy, 0.08}, {sx, sy, 0.48}, 0.015, mat, owner));
                pl.add(make_cylinder({sx, sy, 0.0}, 0.04, 0.08, mat, owner));
            }
        pl.add(make_capsule({-0.47, -0.25, 1.0}, {-0.47, 0.25, 1.0}, 0.015, mat, owner));
        for (double sy : {-0.25, 0.25})
            pl.add(make_capsule({-0.45, sy, 0.86}, {-0.47, sy, 1.0}, 0.012, mat, owner));
    }
    return pl.box(st.heading);
}

}  // namespace persontrack::sim
