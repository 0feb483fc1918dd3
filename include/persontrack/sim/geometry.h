// Vector maths (Eigen) and analytic ray-primitive intersection for the scene ray caster.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "persontrack/numeric.h"

namespace persontrack::sim {

using V3 = Eigen::Vector3d;
// Rotation whose columns are the local axes in world coordinates: world = R * local.
using Frame3 = Eigen::Matrix3d;

// Unit vector along a; +z for the zero vector (a degenerate normal still points somewhere).
inline V3 normalized(const V3& a) {
    const double n = a.norm();
    return n > 0 ? V3(a * (1.0 / n)) : V3::UnitZ();
}

Frame3 yaw_frame(double yaw);                             // about +z
Frame3 ypr_frame(double yaw, double pitch, double roll);  // R = Rz(yaw) Ry(pitch) Rx(roll)
Frame3 frame_from_z(V3 z_axis, V3 x_hint);                // z column = z_axis, x ~ x_hint

inline double deg2rad(double d) { return d * kPi<double> / 180.0; }

enum class PrimKind : uint8_t { Box, Capsule, Ellipsoid, Cylinder };

// One solid of the scene. owner 0 = static background, else a person or mover id.
struct Primitive {
    PrimKind kind = PrimKind::Box;
    uint8_t material = 0;
    uint32_t owner = 0;
    V3 c = V3::Zero();              // Box/Ellipsoid centre; Capsule end a; Cylinder base centre
    V3 b = V3::Zero();              // Capsule end b
    V3 half{0.5, 0.5, 0.5};         // Box half extents / Ellipsoid radii (local axes)
    double radius = 0.1;            // Capsule/Cylinder radius
    double height = 1.0;            // Cylinder height (vertical, upward from c)
    Frame3 f = Frame3::Identity();  // Box/Ellipsoid orientation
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
