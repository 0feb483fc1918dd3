// Algorithm 1 on the organised image: the search window is bounded by range and beam spacing.
#include "persontrack/perception/supervoxel.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace persontrack::perception {

namespace {

// Visits every pixel of the window around `seed` that may lie within `radius` of it.
template <typename F>
void for_window(const ScanPoints& scan, const ScanGeometry& geom, int seed, float radius, F&& f) {
    const int w = scan.w;
    const int row = seed / w, col = seed % w;
    const float half = cone_half_angle(radius, scan.range_m[seed]);
    int r0, r1;
    geom.rows_within(geom.altitude[row], half + geom.max_row_step * 0.05f, r0, r1);
    r0 = std::min(r0, row);
    r1 = std::max(r1, row);
    const int hc = geom.col_half_window(half, geom.altitude[row]);
    for (int r = r0; r <= r1; ++r) {
        const int base = r * w;
        if (2 * hc + 1 >= w) {
            for (int c = 0; c < w; ++c) f(base + c);
            continue;
        }
        for (int dc = -hc; dc <= hc; ++dc) {
            int c = col + dc;
            c += c < 0 ? w : (c >= w ? -w : 0);
            f(base + c);
        }
    }
}

// The floor histogram's bins: 5 cm from 6 m below the sensor to 0.3 m below it.
constexpr float kFloorBin = 0.05f, kFloorLow = -6.f, kFloorHigh = -0.3f;

// Points favour what is near (returns per square metre fall with the range squared, more so at
// grazing incidence): on a narrow view the lowest beam's rings on near bodies and walls outnumber
// a floor seen only far away. A voxel is one surface patch (at most 2r across) at any range, so a
// 0.25 m window entirely below the chosen level seen in more patches than that level's +-0.1 m
// is the floor (the lowest such), and what the chosen level held stands on it.
size_t lowest_level_in_more_patches(const VoxelSet& set, size_t bin, size_t bins) {
    std::vector<int> patches(bins, 0);
    for (const auto& v : set.voxels) {
        if (v.mean.z() >= kFloorHigh || v.mean.z() < kFloorLow || v.dims().z() > 0.1f) continue;
        ++patches[size_t((v.mean.z() - kFloorLow) / kFloorBin)];
    }
    const auto at = [&](long b) { return patches.begin() + b; };
    const long lo = std::max(0L, long(bin) - 2), hi = std::min(long(bins), long(bin) + 3);
    const int chosen = std::accumulate(at(lo), at(hi), 0);
    for (long b = 0; b + 5 <= lo; ++b)
        if (std::accumulate(at(b), at(b + 5), 0) > chosen)
            return size_t(std::max_element(at(b), at(b + 5)) - patches.begin());
    return bin;
}

}  // namespace

void window_neighbours(const ScanPoints& scan, const ScanGeometry& geom, int seed, float radius,
                       std::vector<int>& out) {
    out.clear();
    const float sx = scan.x[seed], sy = scan.y[seed], sz = scan.z[seed];
    const float r2 = radius * radius;
    for_window(scan, geom, seed, radius, [&](int p) {
        if (scan.range_m[p] <= 0.f) return;
        const float dx = scan.x[p] - sx, dy = scan.y[p] - sy, dz = scan.z[p] - sz;
        if (dx * dx + dy * dy + dz * dz <= r2) out.push_back(p);
    });
}

void compute_voxel_stats(const ScanPoints& scan, const int* pixels, int n, SuperVoxel& v) {
    v.count = n;
    const float inf = std::numeric_limits<float>::infinity();
    v.min = Eigen::Vector3f(inf, inf, inf);
    v.max = -v.min;
    double sx = 0, sy = 0, sz = 0, ss = 0, sss = 0, sr = 0, srr = 0;
    for (int i = 0; i < n; ++i) {
        const int p = pixels[i];
        const Eigen::Vector3f q(scan.x[p], scan.y[p], scan.z[p]);
        v.min = v.min.cwiseMin(q);
        v.max = v.max.cwiseMax(q);
        sx += q.x();
        sy += q.y();
        sz += q.z();
        const double s = scan.signal[p], r = scan.reflectivity[p];
        ss += s;
        sss += s * s;
        sr += r;
        srr += r * r;
    }
    const double inv = 1.0 / std::max(n, 1);
    v.mean = Eigen::Vector3f(float(sx * inv), float(sy * inv), float(sz * inv));
    v.mean_signal = float(ss * inv);
    v.var_signal = float(std::max(0.0, sss * inv - ss * inv * ss * inv));
    v.mean_refl = float(sr * inv);
    v.var_refl = float(std::max(0.0, srr * inv - sr * inv * sr * inv));
    v.normal.setZero();
    if (n < 3) return;
    // Covariance about the mean (centred sums keep float precision at long range).
    Eigen::Matrix3f cov = Eigen::Matrix3f::Zero();
    for (int i = 0; i < n; ++i) {
        const int p = pixels[i];
        const Eigen::Vector3f d = Eigen::Vector3f(scan.x[p], scan.y[p], scan.z[p]) - v.mean;
        cov.noalias() += d * d.transpose();
    }
    cov *= float(inv);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> es;
    es.computeDirect(cov);
    // Two distinct directions are needed for a plane; a (noisy) line of points has no normal.
    const Eigen::Vector3f ev = es.eigenvalues();
    if (ev(1) <= 1e-7f || ev(1) < 0.05f * ev(2)) return;
    v.normal = es.eigenvectors().col(0).normalized();
}

void voxelize(const ScanPoints& scan, const ScanGeometry& geom, const VoxelParams& params,
              const std::vector<int>* candidates, VoxelScratch& scratch, VoxelSet& out) {
    out.clear();
    const size_t n = size_t(scan.w) * scan.h;
    auto& owner = scratch.owner;
    auto& pending = scratch.pending;
    pending.clear();
    if (candidates) {
        if (owner.size() != n) owner.assign(n, -2);
        for (int p : *candidates)
            if (scan.range_m[p] >= params.min_range) {
                owner[p] = -1;
                pending.push_back(p);
            }
    } else {
        owner.assign(n, -2);
        for (size_t p = 0; p < n; ++p)
            if (scan.range_m[p] >= params.min_range) {
                owner[p] = -1;
                pending.push_back(int(p));
            }
    }
    const float r = params.radius, r2 = r * r;
    for (int seed : pending) {
        if (owner[seed] != -1) continue;  // already in a voxel
        const int id = int(out.voxels.size());
        SuperVoxel v;
        v.seed = seed;
        v.centre = Eigen::Vector3f(scan.x[seed], scan.y[seed], scan.z[seed]);
        v.range = scan.range_m[seed];
        v.first = int(out.members.size());
        const float sx = v.centre.x(), sy = v.centre.y(), sz = v.centre.z();
        for_window(scan, geom, seed, r, [&](int p) {
            if (owner[p] != -1) return;
            const float dx = scan.x[p] - sx, dy = scan.y[p] - sy, dz = scan.z[p] - sz;
            if (dx * dx + dy * dy + dz * dz > r2) return;
            owner[p] = id;
            out.members.push_back(p);
        });
        compute_voxel_stats(scan, out.members.data() + v.first, int(out.members.size()) - v.first,
                            v);
        out.voxels.push_back(v);
    }
    // Leave the scratch image all "not a candidate" for the next sparse call.
    for (int p : pending) owner[p] = -2;
}

float estimate_floor_z(const VoxelSet& set, const VoxelParams& params) {
    // The floor is the lowest surface below the sensor with a real share of the returns: walls
    // and legs end on it, nothing is below it. Far floor voxels are single-beam lines without a
    // normal, so every voxel's points count, not only the flat ones.
    (void)params;
    constexpr float kBin = kFloorBin, kLow = kFloorLow, kHigh = kFloorHigh;
    std::vector<int> hist(size_t((kHigh - kLow) / kBin) + 1, 0);
    for (const auto& v : set.voxels) {
        if (v.mean.z() >= kHigh || v.mean.z() < kLow) continue;
        if (v.dims().z() > 0.1f) continue;  // a vertical piece, not a surface at one height
        hist[size_t((v.mean.z() - kLow) / kBin)] += v.count;
    }
    const int peak = *std::max_element(hist.begin(), hist.end());
    if (peak < 30) return std::numeric_limits<float>::quiet_NaN();
    const int need = std::max(30, peak / 5);
    size_t bin = 0;
    while (bin < hist.size() && hist[bin] < need) ++bin;
    // Nothing is below the floor: when as many points lie spread more than 0.2 m under that bin
    // (a narrow view sees the floor only far away, as grazing lines over several bins, while the
    // lowest beam's strips on near walls make the peak), the floor is the lowest 0.25 m window
    // holding them.
    if (std::accumulate(hist.begin(), hist.begin() + long(bin > 4 ? bin - 4 : 0), 0) >= need) {
        for (size_t b = 0; b + 5 <= bin; ++b)
            if (std::accumulate(hist.begin() + long(b), hist.begin() + long(b + 5), 0) >= need) {
                bin = size_t(std::max_element(hist.begin() + long(b), hist.begin() + long(b + 5)) -
                             hist.begin());
                break;
            }
    }
    bin = lowest_level_in_more_patches(set, bin, hist.size());
    // Points-weighted mean height of the near-horizontal voxels around that bin.
    double s = 0, c = 0;
    for (const auto& v : set.voxels) {
        if (v.mean.z() >= kHigh || v.mean.z() < kLow || v.dims().z() > 0.1f) continue;
        const long b = long((v.mean.z() - kLow) / kBin);
        if (std::labs(b - long(bin)) <= 1) {
            s += double(v.mean.z()) * v.count;
            c += v.count;
        }
    }
    return float(s / c);
}

void mark_ground(VoxelSet& set, float floor_z, const VoxelParams& params) {
    const bool have_floor = !std::isnan(floor_z);
    for (auto& v : set.voxels) {
        const bool flat = v.count >= 3 && std::fabs(v.normal.z()) >= params.ground_normal_z;
        if (!have_floor) {
            v.ground = false;
            continue;
        }
        const float h = v.mean.z() - floor_z;
        // Far floor voxels are one beam wide (no normal): flat by their own height span.
        const bool level = flat || (v.normal.squaredNorm() == 0.f && v.dims().z() < 0.06f);
        v.ground = (level && h < params.ground_max_height) || h < params.floor_band;
    }
}

}  // namespace persontrack::perception
