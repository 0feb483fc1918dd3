// Small vector maths and analytic ray-primitive intersection for the scene ray caster.
#pragma once

#include <cmath>
#include <cstdint>

namespace persontrack::sim {

struct V3 {
    double x = 0, y = 0, z = 0;
};
inline V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator*(V3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
inline V3 operator*(double s, V3 a) { return a * s; }
inline double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3 cross(V3 a, V3 b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(V3 a) { return std::sqrt(dot(a, a)); }
inline V3 normalized(V3 a) {
    const double n = norm(a);
    return n > 0 ? a * (1.0 / n) : V3{0, 0, 1};
}

// Rotation as three orthonormal axis vectors (the columns of R): world = R * local.
struct Frame3 {
    V3 ax{1, 0, 0}, ay{0, 1, 0}, az{0, 0, 1};
    V3 to_world(V3 l) const { return ax * l.x + ay * l.y + az * l.z; }
    V3 to_local(V3 w) const { return {dot(ax, w), dot(ay, w), dot(az, w)}; }
};
Frame3 yaw_frame(double yaw);                             // about +z
Frame3 ypr_frame(double yaw, double pitch, double roll);  // R = Rz(yaw) Ry(pitch) Rx(roll)
Frame3 compose(const Frame3& a, const Frame3& b);         // a * b
Frame3 frame_from_z(V3 z_axis, V3 x_hint);                // az = z_axis, ax ~ x_hint

constexpr double kPi = 3.14159265358979323846;
inline double deg2rad(double d) { return d * kPi / 180.0; }

enum class PrimKind : uint8_t { Box, Capsule, Ellipsoid, Cylinder };

// One solid of the scene. owner 0 = static background, else a person or mover id.
struct Primitive {
    PrimKind kind = PrimKind::Box;
    uint8_t material = 0;
    uint32_t owner = 0;
    V3 c;                    // Box/Ellipsoid centre; Capsule end a; Cylinder base centre
    V3 b;                    // Capsule end b
    V3 half{0.5, 0.5, 0.5};  // Box half extents / Ellipsoid radii (local axes)
    double radius = 0.1;     // Capsule/Cylinder radius
    double height = 1.0;     // Cylinder height (vertical, upward from c)
    Frame3 f;                // Box/Ellipsoid orientation
};

// Bounding sphere, for azimuth culling.
void bounding_sphere(const Primitive& p, V3& centre, double& radius);
// World-axis bounding box of a primitive.
void bounding_box(const Primitive& p, V3& lo, V3& hi);

// Nearest t in (t_min, t_max) where origin + t*dir (dir unit) enters p; writes the outward
// normal. Returns false when there is no such hit.
bool intersect(const Primitive& p, V3 origin, V3 dir, double t_min, double t_max, double& t,
               V3& normal);

Primitive make_box(V3 centre, V3 half, const Frame3& f, uint8_t material, uint32_t owner);
Primitive make_capsule(V3 a, V3 b, double radius, uint8_t material, uint32_t owner);
Primitive make_ellipsoid(V3 centre, V3 radii, const Frame3& f, uint8_t material, uint32_t owner);
Primitive make_cylinder(V3 base, double radius, double height, uint8_t material, uint32_t owner);

}  // namespace persontrack::sim
