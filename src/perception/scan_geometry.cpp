// Beam layout from the directions: per-row altitude, column azimuth step and orientation.
#include "persontrack/perception/scan_geometry.h"

#include <algorithm>
#include <cmath>

#include "persontrack/numeric.h"

namespace persontrack::perception {

namespace {
constexpr float kAngleMargin = 0.002f;  // rad: residual beam azimuth error after destaggering
constexpr float kOffsetMargin = 0.06f;  // m: twice the beam origin offset (points are off the ray)
}  // namespace

float wrap_angle(float a) {
    while (a > kPi<float>) a -= 2 * kPi<float>;
    while (a < -kPi<float>) a += 2 * kPi<float>;
    return a;
}

float cone_half_angle(float radius, float dist) {
    const float rr = radius + kOffsetMargin;
    if (dist <= rr) return kPi<float>;
    return std::asin(rr / dist) + kAngleMargin;
}

int ScanGeometry::col_of(float azimuth) const {
    float d = (azimuth - az0) * az_sign / col_step;
    int c = int(std::lround(d)) % w;
    return c < 0 ? c + w : c;
}

void ScanGeometry::rows_within(float el, float half, int& r0, int& r1) const {
    r0 = h;
    r1 = -1;
    for (int r = 0; r < h; ++r) {
        if (std::fabs(altitude[r] - el) <= half) {
            r0 = std::min(r0, r);
            r1 = std::max(r1, r);
        }
    }
}

int ScanGeometry::col_half_window(float half, float el) const {
    const float ce = std::cos(std::fabs(el));
    if (half >= kPi<float> / 2 || ce <= 0.f) return w / 2;
    const float s = std::sin(half) / ce;  // widest azimuth deviation inside the cone
    if (s >= 1.f) return w / 2;
    const float az = std::asin(s) + 2 * az_slack;
    return std::min(w / 2, int(std::ceil(az / col_step)) + 1);
}

float ScanGeometry::elevation_of(const Eigen::Vector3f& p) const {
    const float dist = p.norm();
    if (dist <= 0) return 0.f;
    const float z = levelled ? to_sensor.row(2).dot(p) : p.z();
    return std::asin(std::clamp(z / dist, -1.f, 1.f));
}

float ScanGeometry::azimuth_of(const Eigen::Vector3f& p) const {
    if (!levelled) return std::atan2(p.y(), p.x());
    const Eigen::Vector3f s = to_sensor * p;
    return std::atan2(s.y(), s.x());
}

ScanGeometry make_scan_geometry(const ScanPoints& scan) {
    ScanGeometry g;
    g.w = scan.w;
    g.h = scan.h;
    if (scan.w <= 0 || scan.h <= 0 || scan.dir_z.size() != size_t(scan.w) * scan.h) return g;
    const int w = scan.w;
    g.altitude.resize(scan.h);
    std::vector<float> a(w);
    for (int r = 0; r < scan.h; ++r) {
        // The median over columns is robust to a few odd pixels. asin never decreases, so the
        // median's asin is the median of the asins: one asin a row, not one a pixel.
        for (int c = 0; c < w; ++c) a[c] = std::clamp(scan.dir_z[size_t(r) * w + c], -1.f, 1.f);
        std::nth_element(a.begin(), a.begin() + w / 2, a.end());
        g.altitude[r] = std::asin(a[w / 2]);
    }
    for (int r = 1; r < scan.h; ++r)
        g.max_row_step = std::max(g.max_row_step, std::fabs(g.altitude[r] - g.altitude[r - 1]));
    if (scan.h == 1) g.max_row_step = 0.03f;
    g.col_step = 2 * kPi<float> / w;
    const size_t mid = size_t(scan.h / 2) * w;
    g.az0 = std::atan2(scan.dir_y[mid], scan.dir_x[mid]);
    const float az1 = std::atan2(scan.dir_y[mid + 1], scan.dir_x[mid + 1]);
    float d = az1 - g.az0;
    if (d > kPi<float>) d -= 2 * kPi<float>;
    if (d < -kPi<float>) d += 2 * kPi<float>;
    g.az_sign = d >= 0 ? 1.f : -1.f;
    // Destaggering aligns columns only to the pixel shift; beams keep a residual azimuth offset.
    for (int r = 0; r < scan.h; ++r)
        for (int c = 0; c < w; ++c) {
            const size_t p = size_t(r) * w + c;
            const float az = std::atan2(scan.dir_y[p], scan.dir_x[p]);
            float e = az - (g.az0 + g.az_sign * g.col_step * c);
            e = std::fmod(e + 3 * kPi<float>, 2 * kPi<float>) - kPi<float>;
            g.az_slack = std::max(g.az_slack, std::fabs(e));
        }
    g.az_slack = std::min(g.az_slack, 0.1f);
    return g;
}

bool hidden_behind_closer(const ScanPoints& scan, const ScanGeometry& geom,
                          const Eigen::Vector3f& c, float min_range) {
    const float dist = c.norm();
    if (dist <= 0 || !geom.valid()) return false;
    const float el = geom.elevation_of(c);
    const int col = geom.col_of(geom.azimuth_of(c));
    int r0, r1;
    geom.rows_within(el, geom.max_row_step, r0, r1);
    int closer = 0, total = 0;
    for (int r = r0; r <= r1; ++r)
        for (int dc = -2; dc <= 2; ++dc) {
            const int cc = ((col + dc) % scan.w + scan.w) % scan.w;
            const float range = scan.range_m[size_t(r) * scan.w + cc];
            ++total;
            closer += range > min_range && range < dist - 0.4f;
        }
    return total > 0 && 2 * closer >= total;
}

}  // namespace persontrack::perception
