// Decoded scan -> destaggered point image with per-pixel beam directions: per image row, two
// contiguous runs (the destagger shift splits a row in two), each a branch-free loop over the
// precomputed float geometry (point_lut.h) that the compiler vectorises.
#include "persontrack/perception/scan_points.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace persontrack::perception {

void ScanPoints::resize(int width, int height) {
    w = width;
    h = height;
    rays_from = 0;
    const size_t n = size_t(w) * h;
    x.assign(n, 0.f);
    y.assign(n, 0.f);
    z.assign(n, 0.f);
    range_m.assign(n, 0.f);
    signal.assign(n, 0);
    reflectivity.assign(n, 0);
    dir_x.assign(n, 0.f);
    dir_y.assign(n, 0.f);
    dir_z.assign(n, 0.f);
}

namespace {

// One contiguous run: `n` staggered pixels from `src` (first column `col`) to `dst`.
struct Run {
    size_t src, dst;
    int col, n;
};

// One pixel as the SDK's cartesian in double, rounded to float once: xyz = range * direction +
// offset, the offset rebuilt from the column's origin (its rounding is 1e-18 m, far below a
// float's). A zero range masks the point to the origin, range 0.
inline void pixel(int i, double bo, const uint32_t* __restrict mm, const double* __restrict kx,
                  const double* __restrict ky, const double* __restrict kz,
                  const double* __restrict ox, const double* __restrict oy,
                  const double* __restrict oz, float* __restrict x, float* __restrict y,
                  float* __restrict z, float* __restrict rm) {
    const double a = double(int32_t(mm[i]));  // 20-bit counts: the signed conversion is exact
    const double keep = mm[i] != 0 ? 1.0 : 0.0;
    const double xi = (a * kx[i] + (ox[i] - bo * kx[i])) * keep,
                 yi = (a * ky[i] + (oy[i] - bo * ky[i])) * keep,
                 zi = (a * kz[i] + (oz[i] - bo * kz[i])) * keep;
    x[i] = float(xi);
    y[i] = float(yi);
    z[i] = float(zi);
    rm[i] = float(std::sqrt(xi * xi + yi * yi + zi * zi));
}

// The pointers are parameters of a function not inlined so that gcc keeps their __restrict (no
// run-time alias checks); 8 pixels a step so that gcc's -O2 cost model vectorises the step (no
// scalar epilogue), the rest singly.
__attribute__((noinline)) void points(int n, double bo, const uint32_t* __restrict mm,
                                      const double* __restrict kx, const double* __restrict ky,
                                      const double* __restrict kz, const double* __restrict ox,
                                      const double* __restrict oy, const double* __restrict oz,
                                      float* __restrict x, float* __restrict y, float* __restrict z,
                                      float* __restrict rm) {
    constexpr int kStep = 8;
    int i = 0;
    for (; i + kStep <= n; i += kStep)
        for (int j = 0; j < kStep; ++j) pixel(i + j, bo, mm, kx, ky, kz, ox, oy, oz, x, y, z, rm);
    for (; i < n; ++i) pixel(i, bo, mm, kx, ky, kz, ox, oy, oz, x, y, z, rm);
}

void run_points(const uint32_t* range, const PointLut& lut, const Run& r, ScanPoints& out) {
    points(r.n, lut.beam_offset_counts, range + r.src, lut.per_count_x.data() + r.dst,
           lut.per_count_y.data() + r.dst, lut.per_count_z.data() + r.dst,
           lut.origin_x.data() + r.col, lut.origin_y.data() + r.col, lut.origin_z.data() + r.col,
           out.x.data() + r.dst, out.y.data() + r.dst, out.z.data() + r.dst,
           out.range_m.data() + r.dst);
}

template <typename T>
void copy_run(const std::vector<T>& from, std::vector<T>& to, const Run& r) {
    if (from.size() < r.src + size_t(r.n))
        std::fill_n(to.begin() + std::ptrdiff_t(r.dst), r.n, T(0));
    else
        std::memcpy(to.data() + r.dst, from.data() + r.src, size_t(r.n) * sizeof(T));
}

void zero_points(ScanPoints& out, bool rays) {
    for (auto* v : {&out.x, &out.y, &out.z, &out.range_m}) std::fill(v->begin(), v->end(), 0.f);
    if (!rays) return;
    for (auto* v : {&out.dir_x, &out.dir_y, &out.dir_z}) std::fill(v->begin(), v->end(), 0.f);
    out.rays_from = 0;
}

// The rays are the sensor's, the same every scan: copied only when the LUT changes.
void copy_rays(const PointLut& lut, ScanPoints& out) {
    if (out.rays_from == lut.id) return;
    out.dir_x = lut.dir_x;
    out.dir_y = lut.dir_y;
    out.dir_z = lut.dir_z;
    out.rays_from = lut.id;
}

}  // namespace

void make_scan_points(const ouster::LidarScan& scan, const PointLut& lut, ScanPoints& out) {
    const int w = scan.w, h = scan.h;
    const size_t n = size_t(w) * h;
    out.frame_id = scan.frame_id;
    out.sensor_time_ns = scan.sensor_time_ns();
    if (out.w != w || out.h != h || out.x.size() != n) out.resize(w, h);
    const bool lut_fits = lut.w == w && lut.h == h && lut.id != 0;
    const bool fits = lut_fits && scan.range.size() == n;
    if (lut_fits) copy_rays(lut, out);
    if (!fits) zero_points(out, !lut_fits);
    for (int row = 0; row < h; ++row) {
        const int s = lut_fits ? lut.shift_by_row[size_t(row)] : 0;
        const size_t base = size_t(row) * w;
        // Staggered columns [0, w - s) go to [s, w), columns [w - s, w) to [0, s).
        for (const Run& r :
             {Run{base, base + size_t(s), 0, w - s}, Run{base + size_t(w - s), base, w - s, s}}) {
            if (r.n == 0) continue;
            if (fits) run_points(scan.range.data(), lut, r, out);
            copy_run(scan.signal, out.signal, r);
            copy_run(scan.reflectivity, out.reflectivity, r);
        }
    }
}

}  // namespace persontrack::perception
