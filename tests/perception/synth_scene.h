// A tiny ray-caster for perception tests: boxes, vertical elliptic cylinders and spheres seen by an
// OS1-32-like beam layout, so tests get organised destaggered images with known truth.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "persontrack/numeric.h"
#include "persontrack/perception/scan_points.h"

namespace pt_synth {

constexpr float kPi = persontrack::kPi<float>;  // the shared constant, as a float

struct Prim {
    enum Kind { Box, Cylinder, Sphere } kind = Box;
    float a[3] = {0, 0, 0};  // box min / cylinder centre (x, y, z0) / sphere centre
    float b[3] = {0, 0, 0};  // box max / cylinder (rx, ry, z1) / sphere (radius, -, -)
    uint16_t signal = 400;
    uint8_t reflectivity = 50;
};

struct Scene {
    std::vector<Prim> prims;
    float floor_z = -1.2f;  // sensor 1.2 m above the floor
    bool floor = true;
    uint16_t floor_signal = 500;
    uint8_t floor_refl = 60;

    void box(float x0, float y0, float z0, float x1, float y1, float z1, uint16_t s = 800,
             uint8_t r = 120) {
        Prim p;
        p.kind = Prim::Box;
        p.a[0] = x0, p.a[1] = y0, p.a[2] = z0, p.b[0] = x1, p.b[1] = y1, p.b[2] = z1;
        p.signal = s, p.reflectivity = r;
        prims.push_back(p);
    }
    void cylinder(float cx, float cy, float rx, float ry, float z0, float z1, uint16_t s,
                  uint8_t r) {
        Prim p;
        p.kind = Prim::Cylinder;
        p.a[0] = cx, p.a[1] = cy, p.a[2] = z0, p.b[0] = rx, p.b[1] = ry, p.b[2] = z1;
        p.signal = s, p.reflectivity = r;
        prims.push_back(p);
    }
    void sphere(float cx, float cy, float cz, float rad, uint16_t s, uint8_t r) {
        Prim p;
        p.kind = Prim::Sphere;
        p.a[0] = cx, p.a[1] = cy, p.a[2] = cz, p.b[0] = rad;
        p.signal = s, p.reflectivity = r;
        prims.push_back(p);
    }
    // A 1.7 m person standing at (x, y): legs, torso, head, arms; shoulders along y.
    void person(float x, float y, bool arms_out = false, float height = 1.7f) {
        const float f = floor_z, k = height / 1.7f;
        const uint16_t s = 300;
        const uint8_t r = 40;
        cylinder(x, y - 0.1f, 0.07f, 0.07f, f, f + 0.8f * k, s, r);
        cylinder(x, y + 0.1f, 0.07f, 0.07f, f, f + 0.8f * k, s, r);
        cylinder(x, y, 0.13f, 0.21f, f + 0.8f * k, f + 1.45f * k, s, r);
        sphere(x, y, f + 1.58f * k, 0.11f * k, s, r);
        if (arms_out) {
            box(x - 0.05f, y - 0.9f, f + 1.33f * k, x + 0.05f, y - 0.2f, f + 1.41f * k, s, r);
            box(x - 0.05f, y + 0.2f, f + 1.33f * k, x + 0.05f, y + 0.9f, f + 1.41f * k, s, r);
        } else {
            cylinder(x, y - 0.27f, 0.05f, 0.05f, f + 0.75f * k, f + 1.4f * k, s, r);
            cylinder(x, y + 0.27f, 0.05f, 0.05f, f + 0.75f * k, f + 1.4f * k, s, r);
        }
    }
    // A closed office: 12 x 10 m walls (sensor off-centre), ceiling, a desk and a shelf.
    void office() {
        const float f = floor_z, top = f + 2.7f;
        box(-4.f, -4.f, f, 8.f, -3.9f, top);
        box(-4.f, 5.9f, f, 8.f, 6.f, top);
        box(-4.f, -4.f, f, -3.9f, 6.f, top);
        box(7.9f, -4.f, f, 8.f, 6.f, top);
        box(-4.f, -4.f, top, 8.f, 6.f, top + 0.05f, 600, 90);
        box(3.f, 3.f, f, 4.2f, 3.6f, f + 0.75f, 650, 100);       // desk
        box(-2.5f, -3.9f, f, -0.5f, -3.4f, f + 1.9f, 700, 140);  // shelf along a wall
    }
};

// Ray-box slab test; returns entry distance or +inf.
inline float hit_box(const Prim& p, const float d[3]) {
    float t0 = 0, t1 = std::numeric_limits<float>::infinity();
    for (int i = 0; i < 3; ++i) {
        if (std::fabs(d[i]) < 1e-9f) {
            if (0 < p.a[i] || 0 > p.b[i]) return std::numeric_limits<float>::infinity();
            continue;
        }
        float ta = p.a[i] / d[i], tb = p.b[i] / d[i];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
    }
    return t0 <= t1 && t0 > 0 ? t0 : std::numeric_limits<float>::infinity();
}

inline float hit_cylinder(const Prim& p, const float d[3]) {
    const float inf = std::numeric_limits<float>::infinity();
    const float cx = p.a[0], cy = p.a[1], z0 = p.a[2], rx = p.b[0], ry = p.b[1], z1 = p.b[2];
    // ((t dx - cx)/rx)^2 + ((t dy - cy)/ry)^2 = 1
    const float A = d[0] * d[0] / (rx * rx) + d[1] * d[1] / (ry * ry);
    const float B = -2 * (d[0] * cx / (rx * rx) + d[1] * cy / (ry * ry));
    const float C = cx * cx / (rx * rx) + cy * cy / (ry * ry) - 1;
    float best = inf;
    const float disc = B * B - 4 * A * C;
    if (A > 1e-12f && disc >= 0) {
        const float t = (-B - std::sqrt(disc)) / (2 * A);
        const float z = t * d[2];
        if (t > 0 && z >= z0 && z <= z1) best = t;
    }
    for (float zc : {z0, z1}) {  // caps
        if (std::fabs(d[2]) < 1e-9f) continue;
        const float t = zc / d[2];
        if (t <= 0 || t >= best) continue;
        const float ex = (t * d[0] - cx) / rx, ey = (t * d[1] - cy) / ry;
        if (ex * ex + ey * ey <= 1) best = t;
    }
    return best;
}

inline float hit_sphere(const Prim& p, const float d[3]) {
    const float b = d[0] * p.a[0] + d[1] * p.a[1] + d[2] * p.a[2];
    const float c = p.a[0] * p.a[0] + p.a[1] * p.a[1] + p.a[2] * p.a[2] - p.b[0] * p.b[0];
    const float disc = b * b - c;
    if (disc < 0) return std::numeric_limits<float>::infinity();
    const float t = b - std::sqrt(disc);
    return t > 0 ? t : std::numeric_limits<float>::infinity();
}

struct Sensor {
    int w = 1024, h = 32;
    float fov_up_deg = 22.5f, fov_down_deg = -22.5f;
    float range_noise = 0.01f;  // m, 1 sigma
    float max_range = 40.f;
};

// Renders the scene into a destaggered ScanPoints image (column azimuth decreasing like Ouster's).
inline persontrack::perception::ScanPoints render(const Scene& scene, const Sensor& sensor = {},
                                                  uint32_t seed = 1, uint16_t frame_id = 0) {
    persontrack::perception::ScanPoints out;
    out.resize(sensor.w, sensor.h);
    out.frame_id = frame_id;
    out.sensor_time_ns = uint64_t(frame_id) * 100000000ull;
    std::mt19937 rng(seed);
    std::normal_distribution<float> noise(0.f, sensor.range_noise);
    std::normal_distribution<float> sig_noise(0.f, 1.f);
    for (int r = 0; r < sensor.h; ++r) {
        const float alt = (sensor.fov_up_deg +
                           (sensor.fov_down_deg - sensor.fov_up_deg) * r / float(sensor.h - 1)) *
                          kPi / 180.f;
        for (int c = 0; c < sensor.w; ++c) {
            const float az = 2 * kPi - c * 2 * kPi / sensor.w;
            const float d[3] = {std::cos(az) * std::cos(alt), std::sin(az) * std::cos(alt),
                                std::sin(alt)};
            const size_t p = size_t(r) * sensor.w + c;
            out.dir_x[p] = d[0];
            out.dir_y[p] = d[1];
            out.dir_z[p] = d[2];
            float best = std::numeric_limits<float>::infinity();
            uint16_t s = 0;
            uint8_t refl = 0;
            if (scene.floor && d[2] < -1e-6f) {
                best = scene.floor_z / d[2];
                s = scene.floor_signal;
                refl = scene.floor_refl;
            }
            for (const Prim& pr : scene.prims) {
                const float t = pr.kind == Prim::Box        ? hit_box(pr, d)
                                : pr.kind == Prim::Cylinder ? hit_cylinder(pr, d)
                                                            : hit_sphere(pr, d);
                if (t < best) {
                    best = t;
                    s = pr.signal;
                    refl = pr.reflectivity;
                }
            }
            if (!(best < sensor.max_range)) continue;
            const float t = best + noise(rng);
            out.x[p] = t * d[0];
            out.y[p] = t * d[1];
            out.z[p] = t * d[2];
            out.range_m[p] = t;
            out.signal[p] = uint16_t(std::max(1.f, s * (1.f + 0.04f * sig_noise(rng))));
            out.reflectivity[p] = uint8_t(std::clamp(refl + 2.f * sig_noise(rng), 1.f, 255.f));
        }
    }
    return out;
}

}  // namespace pt_synth
