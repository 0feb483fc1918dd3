// Mixed-pixel filter on the destaggered range image, before anything is voxelized.
#include "persontrack/perception/mixed_pixels.h"

#include <algorithm>
#include <cmath>

namespace persontrack::perception {

namespace {

float range_at(const ScanPoints& scan, int row, int col) {
    if (row < 0 || row >= scan.h) return 0.f;
    col += col < 0 ? scan.w : (col >= scan.w ? -scan.w : 0);  // the image wraps in azimuth
    return scan.range_m[size_t(row) * size_t(scan.w) + size_t(col)];
}

// The step from range r to the surface on one side (dr, dc), signed; 0 when that side is no
// depth edge (no return, no step, or a surface whose own next pixel moves as much: a grazing
// wall's ranges grow steadily pixel by pixel).
float edge_step(const ScanPoints& scan, int row, int col, int dr, int dc, float r, float t) {
    const float a = range_at(scan, row + dr, col + dc);
    if (a <= 0 || std::fabs(a - r) <= t) return 0.f;
    const float b = range_at(scan, row + 2 * dr, col + 2 * dc);
    if (b <= 0 || std::fabs(a - b) >= 0.5f * std::fabs(a - r)) return 0.f;
    return a - r;
}

bool in_gap(const ScanPoints& scan, int row, int col, int dr, int dc, float r, float t) {
    const float s1 = edge_step(scan, row, col, dr, dc, r, t);
    const float s2 = edge_step(scan, row, col, -dr, -dc, r, t);
    return s1 != 0.f && s2 != 0.f && (s1 > 0) != (s2 > 0);
}

}  // namespace

bool is_mixed_pixel(const ScanPoints& scan, int p, const MixedPixelParams& params) {
    const float r = scan.range_m[size_t(p)];
    if (r <= 0) return false;
    const int row = p / scan.w, col = p % scan.w;
    const float t = std::max(params.step_min_m, params.step_share * r);
    return in_gap(scan, row, col, 0, 1, r, t);
}

int drop_mixed_pixels(const ScanPoints& in, const MixedPixelParams& params, ScanPoints& out) {
    out = in;
    const int n = in.w * in.h;
    if (!params.enabled || int(in.range_m.size()) != n) return 0;
    int dropped = 0;
    for (int p = 0; p < n; ++p) {
        if (!is_mixed_pixel(in, p, params)) continue;
        out.range_m[size_t(p)] = 0.f;  // the ray (dir_*) stays: the pixel is a no-return one
        out.x[size_t(p)] = out.y[size_t(p)] = out.z[size_t(p)] = 0.f;
        ++dropped;
    }
    return dropped;
}

}  // namespace persontrack::perception
