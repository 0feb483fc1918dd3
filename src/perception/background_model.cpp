// Background voxels become per-pixel range intervals, so each new point is tested in O(1).
#include "persontrack/perception/background_model.h"

#include <algorithm>
#include <cmath>

namespace persontrack::perception {

void BackgroundModel::clear() {
    voxels_.clear();
    slots_.clear();
    owner_.clear();
    owner_range_.clear();
    through_.clear();
    seen_.clear();
    streak_.clear();
    seeds_.clear();
    dir_x_.clear();
    dir_y_.clear();
    dir_z_.clear();
    live_ = 0;
    w_ = h_ = 0;
}

void BackgroundModel::add(const ScanPoints& scan, const ScanGeometry& geom, const VoxelSet& set,
                          const std::vector<int>& which, const BackgroundParams& bp,
                          const VoxelParams& vp) {
    const size_t n = size_t(scan.w) * scan.h;
    if (owner_.size() != n) {
        owner_.assign(n, -1);
        owner_range_.assign(n, 0.f);
        w_ = scan.w;
        h_ = scan.h;
        dir_x_ = scan.dir_x;
        dir_y_ = scan.dir_y;
        dir_z_ = scan.dir_z;
    }
    for (int i : which) {
        const SuperVoxel& v = set.voxels[size_t(i)];
        const int id = int(voxels_.size());
        BackgroundVoxel b;
        b.centre = v.centre;
        for (int k = 0; k < v.count; ++k) {
            const int p = set.members[size_t(v.first + k)];
            if (owner_[p] >= 0) continue;  // keep the first surface seen on a pixel
            owner_[p] = id;
            owner_range_[p] = scan.range_m[p];
            ++b.pixels;
        }
        voxels_.push_back(b);
        seeds_.push_back(v.seed);
        ++live_;
    }
    if (slots_.size() != n) slots_.assign(n, Slot{});
    const float rho = bp.radius_factor * vp.radius;
    for (size_t i = voxels_.size() - which.size(); i < voxels_.size(); ++i)
        cover(geom, i, rho, nullptr);
    through_.assign(voxels_.size(), 0);
    seen_.assign(voxels_.size(), 0);
    streak_.resize(voxels_.size(), 0);
}

void BackgroundModel::add_interval(Slot& s, float lo, float hi) {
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

void BackgroundModel::cover(const ScanGeometry& geom, size_t i, float rho,
                            const std::vector<uint8_t>* mark) {
    const BackgroundVoxel& b = voxels_[i];
    const float rho2 = rho * rho;
    const float dist = b.centre.norm();
    const float half = cone_half_angle(rho, dist);
    const float el = dist > 0 ? std::asin(std::clamp(b.centre.z() / dist, -1.f, 1.f)) : 0.f;
    int r0, r1;
    geom.rows_within(el, half, r0, r1);
    const int col = seeds_[i] % geom.w;
    const int hc = geom.col_half_window(half, el);
    const bool all_cols = 2 * hc + 1 >= geom.w;
    for (int r = r0; r <= r1; ++r) {
        for (int dc = all_cols ? 0 : -hc; dc <= (all_cols ? geom.w - 1 : hc); ++dc) {
            int c = all_cols ? dc : col + dc;
            c += c < 0 ? geom.w : (c >= geom.w ? -geom.w : 0);
            const size_t p = size_t(r) * geom.w + c;
            if (mark && !(*mark)[p]) continue;
            const Eigen::Vector3f d(dir_x_[p], dir_y_[p], dir_z_[p]);
            const float t = d.dot(b.centre);
            const float perp2 = b.centre.squaredNorm() - t * t;
            if (perp2 > rho2) continue;
            const float hw = std::sqrt(rho2 - perp2);
            add_interval(slots_[p], t - hw, t + hw);
        }
    }
}

void BackgroundModel::rebuild(const ScanGeometry& geom, const BackgroundParams& bp,
                              const VoxelParams& vp) {
    slots_.assign(size_t(geom.w) * geom.h, Slot{});
    if (owner_.empty()) return;
    const float rho = bp.radius_factor * vp.radius;
    for (size_t i = 0; i < voxels_.size(); ++i)
        if (!voxels_[i].retired) cover(geom, i, rho, nullptr);
}

void BackgroundModel::rebuild_around(const ScanGeometry& geom, const std::vector<size_t>& changed,
                                     float rho) {
    // Mark the windows of the changed voxels, clear them, and re-cover them from live voxels
    // whose own windows can reach them (centres within 2 rho plus the angular slack).
    std::vector<uint8_t> mark(slots_.size(), 0);
    std::vector<size_t> touched;
    for (size_t i : changed) {
        const BackgroundVoxel& b = voxels_[i];
        const float dist = b.centre.norm();
        const float half = cone_half_angle(rho, dist);
        const float el = dist > 0 ? std::asin(std::clamp(b.centre.z() / dist, -1.f, 1.f)) : 0.f;
        int r0, r1;
        geom.rows_within(el, half, r0, r1);
        const int col = seeds_[i] % geom.w;
        const int hc = geom.col_half_window(half, el);
        for (int r = r0; r <= r1; ++r)
            for (int dc = -hc; dc <= hc; ++dc) {
                const int c = ((col + dc) % geom.w + geom.w) % geom.w;
                const size_t p = size_t(r) * geom.w + c;
                if (!mark[p]) {
                    mark[p] = 1;
                    slots_[p] = Slot{};
                }
            }
    }
    for (size_t j = 0; j < voxels_.size(); ++j) {
        if (voxels_[j].retired) continue;
        bool near = false;
        for (size_t i : changed) {
            // Windows are angular: compare directions, scaled by the nearer distance.
            const Eigen::Vector3f& a = voxels_[j].centre;
            const Eigen::Vector3f& b = voxels_[i].centre;
            const float da = a.norm(), db = b.norm();
            if (da <= 0 || db <= 0) {
                near = true;
                break;
            }
            const float ang = std::acos(std::clamp(a.dot(b) / (da * db), -1.f, 1.f));
            if (ang <= cone_half_angle(rho, da) + cone_half_angle(rho, db) + 0.02f) {
                near = true;
                break;
            }
        }
        if (near) cover(geom, j, rho, &mark);
    }
}

int BackgroundModel::retire_see_through(const ScanPoints& scan, const ScanGeometry& geom,
                                        const BackgroundParams& bp, const VoxelParams& vp) {
    if (owner_.size() != size_t(scan.w) * scan.h) return 0;
    std::fill(through_.begin(), through_.end(), 0);
    std::fill(seen_.begin(), seen_.end(), 0);
    const size_t n = owner_.size();
    for (size_t p = 0; p < n; ++p) {
        const int v = owner_[p];
        if (v < 0) continue;
        const float r = scan.range_m[p];
        ++seen_[v];
        if (r == 0.f || r > owner_range_[p] + bp.see_through_margin) ++through_[v];
    }
    int retired = 0;
    std::vector<size_t> newly_retired;
    for (size_t v = 0; v < voxels_.size(); ++v) {
        BackgroundVoxel& b = voxels_[v];
        if (b.retired || seen_[v] < 3) continue;
        if (through_[v] > bp.see_through_share * seen_[v]) {
            if (++streak_[v] >= bp.retire_scans) {
                b.retired = true;
                newly_retired.push_back(v);
                --live_;
                ++retired;
            }
        } else {
            streak_[v] = 0;
        }
    }
    if (retired > 0) {
        // Pixels of retired voxels no longer describe a background surface.
        for (size_t p = 0; p < n; ++p)
            if (owner_[p] >= 0 && voxels_[size_t(owner_[p])].retired) {
                owner_[p] = -1;
                owner_range_[p] = 0.f;
            }
        rebuild_around(geom, newly_retired, bp.radius_factor * vp.radius);
    }
    return retired;
}

}  // namespace persontrack::perception
