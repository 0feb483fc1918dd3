// Row runs of a voxel's window: no modulo, no reloads through the slots, one pass per run.
#include "persontrack/perception/background_cover.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#include <xmmintrin.h>
#endif

#include "persontrack/perception/lanes.h"

namespace persontrack::perception {

namespace {

// Unions [lo, hi] into the slot: into a free or overlapping interval, else widens the nearer
// one and merges the two if they then overlap. Inlined: a call costs more than the union.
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
    // Both slots hold other intervals: widen the nearer one (errs towards "static").
    const float d0 = std::min(std::fabs(lo - s.hi[0]), std::fabs(s.lo[0] - hi));
    const float d1 = std::min(std::fabs(lo - s.hi[1]), std::fabs(s.lo[1] - hi));
    const int k = d0 <= d1 ? 0 : 1;
    s.lo[k] = std::min(s.lo[k], lo);
    s.hi[k] = std::max(s.hi[k], hi);
    // Keep slot intervals disjoint so later unions stay simple.
    if (s.lo[0] <= s.hi[1] && s.hi[0] >= s.lo[1]) {
        s.lo[0] = std::min(s.lo[0], s.lo[1]);
        s.hi[0] = std::max(s.hi[0], s.hi[1]);
        s.lo[1] = 1;
        s.hi[1] = 0;
    }
}

// [lo, hi] along a ray of vertical component dz cut to where it lies within `band` of height cz.
inline bool clip_to_slab(float dz, float cz, float band, float& lo, float& hi) {
    if (std::fabs(dz) < 1e-6f) return std::fabs(cz) <= band;
    float a = (cz - band) / dz, b = (cz + band) / dz;
    if (a > b) std::swap(a, b);
    lo = std::max(lo, a);
    hi = std::min(hi, b);
    return lo <= hi;
}

// What one run needs, copied into locals so that writing the slots reloads none of it.
struct RunKernel {
    float cx, cy, cz, c2, rho2, band;  // band > 0: cut to the floor slab
    bool slab;
};

constexpr size_t kBlock = 256;  // pixels whose distances from the centre are computed at once

using lanes::kLanes;
using lanes::Lanes;
using lanes::load_lanes;
using lanes::store_lanes;

// sqrt of each lane (NaN where negative: those rays miss the sphere and are not read).
inline Lanes sqrt_lanes(Lanes v) {
#if defined(__SSE2__)
    return Lanes(_mm_sqrt_ps(__m128(v)));
#else
    Lanes r;
    for (size_t i = 0; i < kLanes; ++i) r[i] = std::sqrt(v[i]);
    return r;
#endif
}

struct Block {  // one block's pass_block results
    float perp2[kBlock], lo[kBlock], hi[kBlock];
};

// Where each ray of [p0, p0 + n) passes the centre: along the ray t (m) and the squared
// distance perp2; and the stretch [lo, hi] of the ray within rho of it (meaningless where
// perp2 > rho2). The dot product is Eigen's Vector3f::dot as written before (x + (y + z)) and
// sqrt is correctly rounded in every lane, so each float is the scalar code's to the last bit.
void pass_block(const RunKernel& k, const PixelRays& rays, size_t p0, size_t n, Block& out) {
    const float* rx = rays.x + p0;
    const float* ry = rays.y + p0;
    const float* rz = rays.z + p0;
    const float cx = k.cx, cy = k.cy, cz = k.cz, c2 = k.c2, rho2 = k.rho2;
    size_t j = 0;
    for (; j + kLanes <= n; j += kLanes) {
        const Lanes t =
            load_lanes(rx + j) * cx + (load_lanes(ry + j) * cy + load_lanes(rz + j) * cz);
        const Lanes q = c2 - t * t;
        const Lanes hw = sqrt_lanes(rho2 - q);
        store_lanes(out.perp2 + j, q);
        store_lanes(out.lo + j, t - hw);
        store_lanes(out.hi + j, t + hw);
    }
    for (; j < n; ++j) {
        const float t = rx[j] * cx + (ry[j] * cy + rz[j] * cz);
        const float q = c2 - t * t;
        const float hw = q > rho2 ? 0.f : std::sqrt(rho2 - q);  // not read when q > rho2
        out.perp2[j] = q;
        out.lo[j] = t - hw;
        out.hi[j] = t + hw;
    }
}

// Pixels [p0, p1) of one image row, any voxel (slab cut, marks).
void cover_run_any(const RunKernel& k, const PixelRays& rays, const uint8_t* mark, size_t p0,
                   size_t p1, RangeSlot* slots) {
    Block blk;
    const float rho2 = k.rho2, cz = k.cz, band = k.band;
    const bool slab = k.slab;
    for (size_t b = p0; b < p1; b += kBlock) {
        const size_t n = std::min(kBlock, p1 - b);
        pass_block(k, rays, b, n, blk);
        for (size_t j = 0; j < n; ++j) {
            if (blk.perp2[j] > rho2) continue;
            const size_t p = b + j;
            if (mark && !mark[p]) continue;
            float lo = blk.lo[j], hi = blk.hi[j];
            if (slab && !clip_to_slab(rays.z[p], cz, band, lo, hi)) continue;
            add_interval(slots[p], lo, hi);
        }
    }
}

#if defined(__SSE2__)
// (m ? a : b) per lane.
inline __m128 select(__m128 m, __m128 a, __m128 b) {
    return _mm_or_ps(_mm_and_ps(m, a), _mm_andnot_ps(m, b));
}

// The voxel's values in every lane.
struct Broadcast {
    __m128 cx, cy, cz, c2, rho2;
};

// Four pixels of a run whose voxel has no slab cut and no marks (creation): their slots are
// transposed into lanes (all first intervals, all second ones) and the two common cases, a free
// or an overlapping first interval (nine calls in ten), are taken in the lanes; the rest go
// through add_interval. std::min(a, b) is _mm_min_ps(b, a) and std::max(a, b) _mm_max_ps(b, a),
// to the bit (ties, signed zeros, NaN).
inline __attribute__((always_inline)) void cover_four(const Broadcast& k, const PixelRays& rays,
                                                      size_t p, RangeSlot* slots) {
    const __m128 t = _mm_add_ps(_mm_mul_ps(_mm_loadu_ps(rays.x + p), k.cx),
                                _mm_add_ps(_mm_mul_ps(_mm_loadu_ps(rays.y + p), k.cy),
                                           _mm_mul_ps(_mm_loadu_ps(rays.z + p), k.cz)));
    const __m128 q = _mm_sub_ps(k.c2, _mm_mul_ps(t, t));
    const __m128 pass = _mm_cmpngt_ps(q, k.rho2);  // !(perp2 > rho2), as the scalar test
    if (_mm_movemask_ps(pass) == 0) return;
    const __m128 hw = _mm_sqrt_ps(_mm_sub_ps(k.rho2, q));
    const __m128 lo = _mm_sub_ps(t, hw), hi = _mm_add_ps(t, hw);
    // RangeSlot is {lo[0], lo[1], hi[0], hi[1]}: after the transpose s0 holds the four lo[0].
    float* f = &slots[p].lo[0];
    __m128 s0 = _mm_loadu_ps(f), s1 = _mm_loadu_ps(f + 4), s2 = _mm_loadu_ps(f + 8),
           s3 = _mm_loadu_ps(f + 12);
    _MM_TRANSPOSE4_PS(s0, s1, s2, s3);
    const __m128 free0 = _mm_cmpgt_ps(s0, s2);
    const __m128 overlap0 = _mm_and_ps(_mm_cmple_ps(lo, s2), _mm_cmpge_ps(hi, s0));
    const __m128 set = _mm_and_ps(pass, free0);
    const __m128 join = _mm_andnot_ps(free0, _mm_and_ps(pass, overlap0));
    s0 = select(set, lo, select(join, _mm_min_ps(lo, s0), s0));
    s2 = select(set, hi, select(join, _mm_max_ps(hi, s2), s2));
    _MM_TRANSPOSE4_PS(s0, s1, s2, s3);
    _mm_storeu_ps(f, s0);
    _mm_storeu_ps(f + 4, s1);
    _mm_storeu_ps(f + 8, s2);
    _mm_storeu_ps(f + 12, s3);
    const int rest = _mm_movemask_ps(_mm_andnot_ps(_mm_or_ps(set, join), pass));
    if (rest == 0) return;
    alignas(16) float l[4], h[4];
    _mm_store_ps(l, lo);
    _mm_store_ps(h, hi);
    for (int i = 0; i < 4; ++i)
        if (rest & (1 << i)) add_interval(slots[p + size_t(i)], l[i], h[i]);
}

// Pixels [p0, p1) of one image row for a voxel without slab cut or marks.
void cover_run_plain(const RunKernel& k, const PixelRays& rays, size_t p0, size_t p1,
                     RangeSlot* slots) {
    const Broadcast b{_mm_set1_ps(k.cx), _mm_set1_ps(k.cy), _mm_set1_ps(k.cz), _mm_set1_ps(k.c2),
                      _mm_set1_ps(k.rho2)};
    size_t p = p0;
    for (; p + 4 <= p1; p += 4) cover_four(b, rays, p, slots);
    if (p < p1) cover_run_any(k, rays, nullptr, p, p1, slots);
}
#endif

// Pixels [p0, p1) of one image row (contiguous: the window's wrap splits it into two runs).
void cover_run(const RunKernel& k, const PixelRays& rays, const uint8_t* mark, size_t p0, size_t p1,
               RangeSlot* slots) {
#if defined(__SSE2__)
    if (!mark && !k.slab) return cover_run_plain(k, rays, p0, p1, slots);
#endif
    cover_run_any(k, rays, mark, p0, p1, slots);
}

}  // namespace

void cover_voxel(const ScanGeometry& geom, const PixelRays& rays, const CoverVoxel& v, float rho,
                 const uint8_t* mark, RangeSlot* slots) {
    const float dist = v.centre.norm();
    const float half = cone_half_angle(rho, dist);
    const float el = geom.elevation_of(v.centre);
    int r0, r1;
    geom.rows_within(el, half, r0, r1);
    const int w = geom.w;
    const int col = v.seed % w;
    const int hc = geom.col_half_window(half, el);
    // The window's columns as at most two runs [a0, a1) and [b0, b1) of a row.
    int a0 = 0, a1 = w, b0 = 0, b1 = 0;
    if (2 * hc + 1 < w) {
        a0 = col - hc;
        a1 = col + hc + 1;
        if (a0 < 0) {
            b0 = a0 + w;
            b1 = w;
            a0 = 0;
        } else if (a1 > w) {
            b1 = a1 - w;
            a1 = w;
        }
    }
    const RunKernel k{v.centre.x(), v.centre.y(), v.centre.z(),   v.centre.squaredNorm(),
                      rho * rho,    v.slab_band,  v.slab_band > 0};
    for (int r = r0; r <= r1; ++r) {
        const size_t row = size_t(r) * size_t(w);
        cover_run(k, rays, mark, row + size_t(a0), row + size_t(a1), slots);
        if (b1 > b0) cover_run(k, rays, mark, row + size_t(b0), row + size_t(b1), slots);
    }
}

}  // namespace persontrack::perception
