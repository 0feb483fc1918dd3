// The background model's per-pixel cover as it was before background_cover.cpp (git bf7b751,
// BackgroundModel::cover and add_interval, verbatim but for names and the arrays it is given):
// the reference the test compares the new kernel with bit for bit, and bench_background's
// baseline run in the same process.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "persontrack/perception/background_cover.h"
#include "persontrack/perception/scan_geometry.h"
#include "persontrack/perception/scan_points.h"
#include "persontrack/perception/supervoxel.h"

namespace pt_previous {

using persontrack::perception::RangeSlot;
using persontrack::perception::ScanGeometry;

inline void add_interval(RangeSlot& s, float lo, float hi) {
    for (int k = 0; k < 2; ++k) {
        if (s.lo[k] > s.hi[k]) {  // free slot
            s.lo[k] = lo;
            s.hi[k] = hi;
            return;
        }
        if (lo <= s.hi[k] && hi >= s.lo[k]) {  // overlaps: union
            s.lo[k] = std::min(s.lo[k], lo);
            s.hi[k] = std::max(s.hi[k], hi);
            return;
        }
    }
    const float d0 = std::min(std::fabs(lo - s.hi[0]), std::fabs(s.lo[0] - hi));
    const float d1 = std::min(std::fabs(lo - s.hi[1]), std::fabs(s.lo[1] - hi));
    const int k = d0 <= d1 ? 0 : 1;
    s.lo[k] = std::min(s.lo[k], lo);
    s.hi[k] = std::max(s.hi[k], hi);
    if (s.lo[0] <= s.hi[1] && s.hi[0] >= s.lo[1]) {
        s.lo[0] = std::min(s.lo[0], s.lo[1]);
        s.hi[0] = std::max(s.hi[0], s.hi[1]);
        s.lo[1] = 1;
        s.hi[1] = 0;
    }
}

inline bool clip_to_slab(float dz, float cz, float band, float& lo, float& hi) {
    if (std::fabs(dz) < 1e-6f) return std::fabs(cz) <= band;
    float a = (cz - band) / dz, b = (cz + band) / dz;
    if (a > b) std::swap(a, b);
    lo = std::max(lo, a);
    hi = std::min(hi, b);
    return lo <= hi;
}

// One voxel (centre, centre pixel, floor flag) into the slots of its window.
inline void cover(const ScanGeometry& geom, const persontrack::perception::ScanPoints& rays,
                  const persontrack::perception::SuperVoxel& b, float rho, float floor_cover,
                  const std::vector<uint8_t>* mark, std::vector<RangeSlot>& slots) {
    const float rho2 = rho * rho;
    const float dist = b.centre.norm();
    const float half = persontrack::perception::cone_half_angle(rho, dist);
    const float el = geom.elevation_of(b.centre);
    int r0, r1;
    geom.rows_within(el, half, r0, r1);
    const int col = b.seed % geom.w;
    const int hc = geom.col_half_window(half, el);
    const bool all_cols = 2 * hc + 1 >= geom.w;
    const bool slab = b.ground && geom.levelled && floor_cover > 0;
    const float band = std::max(floor_cover, rho);
    for (int r = r0; r <= r1; ++r) {
        for (int dc = all_cols ? 0 : -hc; dc <= (all_cols ? geom.w - 1 : hc); ++dc) {
            int c = all_cols ? dc : col + dc;
            c += c < 0 ? geom.w : (c >= geom.w ? -geom.w : 0);
            const size_t p = size_t(r) * geom.w + c;
            if (mark && !(*mark)[p]) continue;
            const Eigen::Vector3f d(rays.dir_x[p], rays.dir_y[p], rays.dir_z[p]);
            const float t = d.dot(b.centre);
            const float perp2 = b.centre.squaredNorm() - t * t;
            if (perp2 > rho2) continue;
            const float hw = std::sqrt(rho2 - perp2);
            float lo = t - hw, hi = t + hw;
            if (slab && !clip_to_slab(d.z(), b.centre.z(), band, lo, hi)) continue;
            add_interval(slots[p], lo, hi);
        }
    }
}

}  // namespace pt_previous
