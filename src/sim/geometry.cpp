// Analytic ray-primitive intersection (slabs, quadrics, capsule) for the ray caster.
#include "persontrack/sim/geometry.h"

#include <algorithm>

namespace persontrack::sim {

Frame3 yaw_frame(double yaw) {
    const double c = std::cos(yaw), s = std::sin(yaw);
    Frame3 f;
    f << c, -s, 0, s, c, 0, 0, 0, 1;
    return f;
}

Frame3 ypr_frame(double yaw, double pitch, double roll) {
    const double cp = std::cos(pitch), sp = std::sin(pitch);
    const double cr = std::cos(roll), sr = std::sin(roll);
    Frame3 ry, rx;
    ry << cp, 0, sp, 0, 1, 0, -sp, 0, cp;
    rx << 1, 0, 0, 0, cr, -sr, 0, sr, cr;
    return yaw_frame(yaw) * (ry * rx);
}

Frame3 frame_from_z(V3 z_axis, V3 x_hint) {
    const V3 z = normalized(z_axis);
    V3 x = x_hint - z * x_hint.dot(z);
    if (x.norm() < 1e-9) {
        x = std::abs(z.x()) < 0.9 ? V3::UnitX() : V3::UnitY();
        x = x - z * x.dot(z);
    }
    x = normalized(x);
    Frame3 f;
    f << x, z.cross(x), z;
    return f;
}

void bounding_sphere(const Primitive& p, V3& centre, double& radius) {
    switch (p.kind) {
        case PrimKind::Box:
            centre = p.c;
            radius = p.half.norm();
            return;
        case PrimKind::Ellipsoid:
            centre = p.c;
            radius = p.half.maxCoeff();
            return;
        case PrimKind::Capsule:
            centre = (p.c + p.b) * 0.5;
            radius = (p.b - p.c).norm() * 0.5 + p.radius;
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
            e = p.f.cwiseAbs() * p.half;
            lo = p.c - e;
            hi = p.c + e;
            return;
        case PrimKind::Ellipsoid: {
            // Each world axis: the norm of the row of R scaled by the radii.
            e = (p.f * p.half.asDiagonal()).rowwise().norm();
            lo = p.c - e;
            hi = p.c + e;
            return;
        }
        case PrimKind::Capsule: {
            const V3 r{p.radius, p.radius, p.radius};
            lo = p.c.cwiseMin(p.b) - r;
            hi = p.c.cwiseMax(p.b) + r;
            return;
        }
        case PrimKind::Cylinder:
            lo = p.c - V3{p.radius, p.radius, 0};
            hi = p.c + V3{p.radius, p.radius, p.height};
            return;
    }
}

namespace {

bool hit_box(const Primitive& p, V3 o, V3 d, double t_min, double t_max, double& t, V3& n) {
    const V3 oc = p.f.transpose() * (o - p.c), dc = p.f.transpose() * d;
    const V3& h = p.half;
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
    n = p.f.col(axis) * sign;
    return true;
}

bool hit_ellipsoid(const Primitive& p, V3 o, V3 d, double t_min, double t_max, double& t, V3& n) {
    const V3 lo = p.f.transpose() * (o - p.c), ld = p.f.transpose() * d;
    const V3 so = lo.cwiseQuotient(p.half), sd = ld.cwiseQuotient(p.half);
    const double a = sd.dot(sd), b = so.dot(sd), c = so.dot(so) - 1.0;
    const double disc = b * b - a * c;
    if (disc < 0) return false;
    const double tt = (-b - std::sqrt(disc)) / a;
    if (tt <= t_min || tt >= t_max) return false;
    t = tt;
    const V3 q = lo + ld * tt;
    n = normalized(p.f * q.cwiseQuotient(p.half.cwiseProduct(p.half)));
    return true;
}

bool hit_sphere(V3 centre, double r, V3 o, V3 d, double& t) {
    const V3 oc = o - centre;
    const double b = oc.dot(d), c = oc.dot(oc) - r * r;
    const double h = b * b - c;
    if (h < 0) return false;
    t = -b - std::sqrt(h);
    return true;
}

bool hit_capsule(const Primitive& p, V3 o, V3 d, double t_min, double t_max, double& t, V3& n) {
    const V3 ba = p.b - p.c, oa = o - p.c;
    const double baba = ba.dot(ba), bard = ba.dot(d), baoa = ba.dot(oa);
    const double rdoa = d.dot(oa), oaoa = oa.dot(oa), r2 = p.radius * p.radius;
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
    const double s = baba > 0 ? std::clamp((q - p.c).dot(ba) / baba, 0.0, 1.0) : 0.0;
    n = normalized(q - (p.c + ba * s));
    return true;
}

bool hit_cylinder(const Primitive& p, V3 o, V3 d, double t_min, double t_max, double& t, V3& n) {
    double best = t_max;
    bool found = false;
    const double ox = o.x() - p.c.x(), oy = o.y() - p.c.y();
    const double a = d.x() * d.x() + d.y() * d.y();
    if (a > 1e-12) {
        const double b = ox * d.x() + oy * d.y(), c = ox * ox + oy * oy - p.radius * p.radius;
        const double h = b * b - a * c;
        if (h < 0) return false;
        const double ts = (-b - std::sqrt(h)) / a;
        const double z = o.z() + ts * d.z();
        if (ts > t_min && ts < best && z >= p.c.z() && z <= p.c.z() + p.height) {
            best = ts;
            n = normalized({ox + ts * d.x(), oy + ts * d.y(), 0});
            found = true;
        }
    }
    if (std::abs(d.z()) > 1e-12) {
        for (int cap = 0; cap < 2; ++cap) {
            const double zc = p.c.z() + (cap ? p.height : 0.0);
            const double tc = (zc - o.z()) / d.z();
            if (tc <= t_min || tc >= best) continue;
            const double x = ox + tc * d.x(), y = oy + tc * d.y();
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
