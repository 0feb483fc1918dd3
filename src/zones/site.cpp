// Sensor frame -> site frame (site.h).
#include "persontrack/zones/site.h"

#include <cmath>

namespace persontrack::zones {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Rz(yaw) Ry(pitch) Rx(roll) applied to v, or its transpose when inverse.
Vec3 rotate(const SitePose& p, Vec3 v, bool inverse) {
    const double cy = std::cos(p.yaw_deg * kDeg), sy = std::sin(p.yaw_deg * kDeg);
    const double cp = std::cos(p.pitch_deg * kDeg), sp = std::sin(p.pitch_deg * kDeg);
    const double cr = std::cos(p.roll_deg * kDeg), sr = std::sin(p.roll_deg * kDeg);
    const double r[3][3] = {{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
                            {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr},
                            {-sp, cp * sr, cp * cr}};
    const double in[3] = {v.x, v.y, v.z};
    double out[3] = {0, 0, 0};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) out[i] += (inverse ? r[j][i] : r[i][j]) * in[j];
    return {out[0], out[1], out[2]};
}

}  // namespace

Vec3 rotate_to_site(const SitePose& pose, Vec3 v) { return rotate(pose, v, false); }

Vec3 to_site(const SitePose& pose, Vec3 sensor) {
    const Vec3 r = rotate(pose, sensor, false);
    return {r.x + pose.x, r.y + pose.y, r.z + pose.z};
}

Vec3 to_sensor(const SitePose& pose, Vec3 site) {
    return rotate(pose, {site.x - pose.x, site.y - pose.y, site.z - pose.z}, true);
}

void tracks_to_site(const SitePose& pose, perception::FrameResult& result) {
    for (auto* list : {&result.tracks, &result.tentative})
        for (auto& t : *list) {
            const Vec3 p = to_site(pose, {t.x, t.y, t.z});
            const Vec3 v = rotate_to_site(pose, {t.vx, t.vy, 0});
            t.x = float(p.x), t.y = float(p.y), t.z = float(p.z);
            t.vx = float(v.x), t.vy = float(v.y);
        }
}

}  // namespace persontrack::zones
