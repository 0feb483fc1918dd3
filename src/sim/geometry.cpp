// Analytic ray-primitive intersection (slabs, quadrics, capsule) for the ray caster.
#include "persontrack/sim/geometry.h"

#include <algorithm>

namespace persontrack::sim {

Frame3 yaw_frame(double yaw) {
    const double c = std::cos(yaw), s = std::sin(yaw);
    Frame3 f;
    f.ax = {c, s, 0};
    f.ay = {-s, c, 0};
    f.az = {0, 0, 1};
    return f;
}

Frame3 compose(const Frame3& a, const Frame3& b) {
    Frame3 f;
    f.ax = a.to_world(b.ax);
    f.ay = a.to_world(b.ay);
    f.az = a.to_world(b.az);
    return f;
}

Frame3 ypr_frame(double yaw, double pitch, double roll) {
    Frame3 ry, rx;
    const double cp = std::cos(pitch), sp = std::sin(pitch);
    ry.ax = {cp, 0, -sp};
    ry.az = {sp, 0, cp};
    const double cr = std::cos(roll), sr = std::sin(roll);
    rx.ay = {0, cr, sr};
    rx.az = {0, -sr, cr};
    return compose(yaw_frame(yaw), compose(ry, rx));
}

Frame3 frame_from_z(V3 z_axis, V3 x_hint) {
    Frame3 f;
    f.az = normalized(z_axis);
    V3 x = x_hint - f.az * dot(x_hint, f.az);
    if (norm(x) < 1e-9) {
        x = std::abs(f.az.x) < 0.9 ? V3{1, 0, 0} : V3{0, 1, 0};
        x = x - f.az * dot(x, f.az);
    }
    f.ax = normalized(x);
    f.ay = cross(f.az, f.ax);
    return f;
}

void bounding_sphere(const Primitive& p, V3& centre, double& radius) {
    switch (p.kind) {
        case PrimKind::Box:
            centre = p.c;
            radius = norm(p.half);
            return;
        case PrimKind::Ellipsoid:
            centre = p.c;
            radius = std::max({p.half.x, p.half.y, p.half.z});
            return;
        case PrimKind::Capsule:
            centre = (p.c + p.b) * 0.5;
            radius = norm(p.b - p.c) * 0.5 + p.radius;
            return;
        case PrimKind::Cylinder:
            centre = p.c + V3{0, 0, p.height * 0.5};
            radius = std::sqrt(p.radius * p.radius + 0.25 * p.height * p.height);
            return;
    }
}

void bounding_box(const Primitive& p, V3& lo, V3& hi) {
    V3 e;
    switch (p.kind) {
        case PrimKind::Box:
            e = {std::abs(p.f.ax.x) * p.half.x + std::abs(p.f.ay.x) * p.half.y +
                     std::abs(p.f.az.x) * p.half.z,
                 std::abs(p.f.ax.y) * p.half.x + std::abs(p.f.ay.y) * p.half.y +
                     std::abs(p.f.az.y) * p.half.z,
                 std::abs(p.f.ax.z) * p.half.x + std::abs(p.f.ay.z) * p.half.y +
                     std::abs(p.f.az.z) * p.half.z};
            lo = p.c - e;
            hi = p.c + e;
            return;
        case PrimKind::Ellipsoid: {
            auto ext = [&](double a, double b, double c) {
                return std::sqrt(a * a * p.half.x * p.half.x + b * b * p.half.y * p.half.y +
                                 c * c * p.half.z * p.half.z);
            };
            e = {ext(p.f.ax.x, p.f.ay.x, p.f.az.x), ext(p.f.ax.y, p.f.ay.y, p.f.az.y),
                 ext(p.f.ax.z, p.f.ay.z, p.f.az.z)};
            lo = p.c - e;
            hi = p.c + e;
            return;
        }
        case PrimKind::Capsule: {
            const V3 r{p.radius, p.radius, p.radius};
            lo = V3{std::min(p.c.x, p.b.x), std::min(p.c.y, p.b.y), std::min(p.c.z, p.b.z)} - r;
            hi = V3{std::max(p.c.x, p.b.x), std::max(p.c.y, p.b.y), std::max(p.c.z, p.b.z)} + r;
            return;
        }
        case PrimKind::Cylinder:
            lo = {p.c.x - p.radius, p.c.y - p.radius, p.c.z};
            hi = {p.c.x + p.radius, p.c.y + p.radius, p.c.z + p.height};
            return;
    }
}

namespace {

bool hit_box(const Primitive& p, V3 o, V3 d, double t_min, double t_max, double& t, V3& n) {
    const V3 lo = p.f.to_local(o - p.c), ld = p.f.to_local(d);
    const double oc[3] = {lo.x, lo.y, lo.z}, dc[3] = {ld.x, ld.y, ld.z};
    const double h[3] = {p.half.x, p.half.y, p.half.z};
    double t_near = -1e30, t_far = 1e30;
    int axis = 0;
    double sign = 1;
    for (int i = 0; i < 3; ++i) {
        if (std::abs(dc[i]) < 1e-12) {
            if (std::abs(oc[i]) > h[i]) return false;
            continue;
        }
        const double inv = 1.0 / dc[i];
        double t1 = (-h[i] - oc[i]) * inv, t2 = (h[i] - oc[i]) * inv;
        double s = -1;  // entering through the -h face when moving in +
        if (t1 > t2) {
            std::swap(t1, t2);
            s = 1;
        }
        if (t1 > t_near) {
            t_near = t1;
            axis = i;
            sign = s;
        }
        t_far = std::min(t_far, t2);
        if (t_near > t_far) return false;
    }
    if (t_near <= t_min || t_near >= t_max) return false;
    t = t_near;
    const V3 axes[3] = {p.f.ax, p.f.ay, p.f.az};
    n = axes[axis] * sign;
    return true;
}

bool hit_ellipsoid(const Primitive& p, V3 o, V3 d, double t_min, double t_max, double& t, V3& n) {
    const V3 lo = p.f.to_local(o - p.c), ld = p.f.to_local(d);
    const V3 so{lo.x / p.half.x, lo.y / p.half.y, lo.z / p.half.z};
    const V3 sd{ld.x / p.half.x, ld.y / p.half.y, ld.z / p.half.z};
    const double a = dot(sd, sd), b = dot(so, sd), c = dot(so, so) - 1.0;
    const double disc = b * b - a * c;
    if (disc < 0) return false;
    const double tt = (-b - std::sqrt(disc)) / a;
    if (tt <= t_min || tt >= t_max) return false;
    t = tt;
    const V3 q = lo + ld * tt;
    n = normalized(p.f.to_world(
        {q.x / (p.half.x * p.half.x), q.y / (p.half.y * p.half.y), q.z / (p.half.z * p.half.z)}));
    return true;
}

bool hit_sphere(V3 centre, double r, V3 o, V3 d, double& t) {
    const V3 oc = o - centre;
    const double b = dot(oc, d), c = dot(oc, oc) - r * r;
    const double h = b * b - c;
    if (h < 0) return false;
    t = -b - std::sqrt(h);
    return true;
}

bool hit_capsule(const Primitive& p, V3 o, V3 d, double t_min, double t_max, double& t, V3& n) {
    const V3 ba = p.b - p.c, oa = o - p.c;
    const double baba = dot(ba, ba), bard = dot(ba, d), baoa = dot(ba, oa);
    const double rdoa = dot(d, oa), oaoa = dot(oa, oa), r2 = p.radius * p.radius;
    double tt = -1;
    bool found = false;
    const double a = baba - bard * bard;
    if (a > 1e-12) {
        const double b = baba * rdoa - baoa * bard;
        const double c = baba * oaoa - baoa * baoa - r2 * baba;
        const double h = b * b - a * c;
        if (h < 0) return false;
        tt = (-b - std::sqrt(h)) / a;
        const double y = baoa + tt * bard;
        if (y > 0 && y < baba) found = true;
    }
    if (!found) {  // the nearer end cap
        double t1 = 0, t2 = 0;
        const bool h1 = hit_sphere(p.c, p.radius, o, d, t1);
        const bool h2 = hit_sphere(p.b, p.radius, o, d, t2);
        if (!h1 && !h2) return false;
        tt = !h1 ? t2 : !h2 ? t1 : std::min(t1, t2);
    }
    if (tt <= t_min || tt >= t_max) return false;
    t = tt;
    const V3 q = o + d * tt;
    const double s = baba > 0 ? std::clamp(dot(q - p.c, ba) / baba, 0.0, 1.0) : 0.0;
    n = normalized(q - (p.c + ba * s));
    return true;
}

bool hit_cylinder(const Primitive& p, V3 o, V3 d, double t_min, double t_max, double& t, V3& n) {
    double best = t_max;
    bool found = false;
    const double ox = o.x - p.c.x, oy = o.y - p.c.y;
    const double a = d.x * d.x + d.y * d.y;
    if (a > 1e-12) {
        const double b = ox * d.x + oy * d.y, c = ox * ox + oy * oy - p.radius * p.radius;
        const double h = b * b - a * c;
        if (h < 0) return false;
        const double ts = (-b - std::sqrt(h)) / a;
        const double z = o.z + ts * d.z;
        if (ts > t_min && ts < best && z >= p.c.z && z <= p.c.z + p.height) {
            best = ts;
            n = normalized({ox + ts * d.x, oy + ts * d.y, 0});
            found = true;
        }
    }
    if (std::abs(d.z) > 1e-12) {
        for (int cap = 0; cap < 2; ++cap) {
            const double zc = p.c.z + (cap ? p.height : 0.0);
            const double tc = (zc - o.z) / d.z;
            if (tc <= t_min || tc >= best) continue;
            const double x = ox + tc * d.x, y = oy + tc * d.y;
            if (x * x + y * y > p.radius * p.radius) continue;
            best = tc;
            n = {0, 0, cap ? 1.0 : -1.0};
            found = true;
        }
    }
    if (found) t = best;
    return found;
}

}  // namespace

bool intersect(const Primitive& p, V3 origin, V3 dir, double t_min, double t_max, double& t,
               V3& normal) {
    switch (p.kind) {
        case PrimKind::Box:
            return hit_box(p, origin, dir, t_min, t_max, t, normal);
        case PrimKind::Ellipsoid:
            return hit_ellipsoid(p, origin, dir, t_min, t_max, t, normal);
        case PrimKind::Capsule:
            return hit_capsule(p, origin, dir, t_min, t_max, t, normal);
        case PrimKind::Cylinder:
            return hit_cylinder(p, origin, dir, t_min, t_max, t, normal);
    }
    return false;
}

Primitive make_box(V3 centre, V3 half, const Frame3& f, uint8_t material, uint32_t owner) {
    Primitive p;
    p.kind = PrimKind::Box;
    p.c = centre;
    p.half = half;
    p.f = f;
    p.material = material;
    p.owner = owner;
    return p;
}

Primitive make_capsule(V3 a, V3 b, double radius, uint8_t material, uint32_t owner) {
    Primitive p;
    p.kind = PrimKind::Capsule;
    p.c = a;
    p.b = b;
    p.radius = radius;
    p.material = material;
    p.owner = owner;
    return p;
}

Primitive make_ellipsoid(V3 centre, V3 radii, const Frame3& f, uint8_t material, uint32_t owner) {
    Primitive p;
    p.kind = PrimKind::Ellipsoid;
    p.c = centre;
    p.half = radii;
    p.f = f;
    p.material = material;
    p.owner = owner;
    return p;
}

Primitive make_cylinder(V3 base, double radius, double height, uint8_t material, uint32_t owner) {
    Primitive p;
    p.kind = PrimKind::Cylinder;
    p.c = base;
    p.radius = radius;
    p.height = height;
    p.material = material;
    p.owner = owner;
    return p;
}

}  // namespace persontrack::sim
