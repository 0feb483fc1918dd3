// Chaining segmentation: voxel links from a coarse grid, merged with union-find.
#include "persontrack/perception/segmentation.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>

#include "persontrack/numeric.h"
#include "persontrack/perception/object_split.h"
#include "persontrack/perception/scan_geometry.h"

namespace persontrack::perception {

namespace {

struct UnionFind {
    std::vector<int> parent;
    explicit UnionFind(int n) : parent(size_t(n)) { std::iota(parent.begin(), parent.end(), 0); }
    int find(int a) {
        while (parent[a] != a) a = parent[a] = parent[parent[a]];
        return a;
    }
    void unite(int a, int b) {
        a = find(a);
        b = find(b);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
};

}  // namespace

bool linked(const SuperVoxel& a, const SuperVoxel& b, const ScanGeometry& geom,
            const SegmentationParams& params) {
    // eq. 4.1 per axis on the geometric (box) centres; the allowance bridges one beam gap.
    const float range = std::max(a.range, b.range);
    const float gap =
        params.link_margin +
        std::min(params.link_gap_beams * geom.max_row_step * range, params.link_max_gap);
    const Eigen::Vector3f d = (a.box_centre() - b.box_centre()).cwiseAbs();
    const Eigen::Vector3f wd = (a.dims() + b.dims()) * 0.5f;
    if (d.x() > wd.x() + gap || d.y() > wd.y() + gap || d.z() > wd.z() + gap) return false;
    if (params.use_intensity) {  // eq. 4.2, w_I = max of the variances
        const float s =
            std::max(std::sqrt(std::max(a.var_signal, b.var_signal)), params.intensity_min_sigma);
        if (std::fabs(a.mean_signal - b.mean_signal) > 3 * s) return false;
    }
    if (params.use_reflectivity) {  // eq. 4.3
        const float s =
            std::max(std::sqrt(std::max(a.var_refl, b.var_refl)), params.reflectivity_min_sigma);
        if (std::fabs(a.mean_refl - b.mean_refl) > 3 * s) return false;
    }
    return true;
}

void segment(const VoxelSet& set, const ScanGeometry& geom, const SegmentationParams& params,
             std::vector<std::vector<int>>& components) {
    components.clear();
    const int n = int(set.voxels.size());
    if (n == 0) return;
    // Grid cells as large as the longest possible link, so links join neighbouring cells only.
    float max_range = 0;
    for (const auto& v : set.voxels) max_range = std::max(max_range, v.range);
    float cell = 0.4f;
    for (const auto& v : set.voxels) cell = std::max(cell, v.dims().maxCoeff());
    cell += params.link_margin +
            std::min(params.link_gap_beams * geom.max_row_step * max_range, params.link_max_gap);
    auto key_of = [&](int ix, int iy, int iz) -> int64_t {
        return (int64_t(ix + (1 << 20)) << 42) | (int64_t(iy + (1 << 20)) << 21) |
               int64_t(iz + (1 << 20));
    };
    std::vector<std::pair<int64_t, int>> keyed;
    keyed.reserve(size_t(n));
    std::vector<Eigen::Vector3i> cells(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
        const SuperVoxel& v = set.voxels[size_t(i)];
        if (v.ground || v.sparse) continue;
        const Eigen::Vector3f c = v.box_centre() / cell;
        cells[size_t(i)] =
            Eigen::Vector3i(int(std::floor(c.x())), int(std::floor(c.y())), int(std::floor(c.z())));
        keyed.emplace_back(key_of(cells[i].x(), cells[i].y(), cells[i].z()), i);
    }
    std::sort(keyed.begin(), keyed.end());
    UnionFind uf(n);
    for (const auto& [key, i] : keyed) {
        (void)key;
        const Eigen::Vector3i& ci = cells[size_t(i)];
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz) {
                    const int64_t k = key_of(ci.x() + dx, ci.y() + dy, ci.z() + dz);
                    auto it = std::lower_bound(keyed.begin(), keyed.end(),
                                               std::make_pair(k, std::numeric_limits<int>::min()));
                    for (; it != keyed.end() && it->first == k; ++it) {
                        const int j = it->second;
                        if (j <= i) continue;  // each pair once
                        if (uf.find(i) == uf.find(j)) continue;
                        if (linked(set.voxels[size_t(i)], set.voxels[size_t(j)], geom, params))
                            uf.unite(i, j);
                    }
                }
    }
    std::vector<int> comp_of(size_t(n), -1);
    for (const auto& [key, i] : keyed) {
        (void)key;
        const int root = uf.find(i);
        if (comp_of[size_t(root)] < 0) {
            comp_of[size_t(root)] = int(components.size());
            components.emplace_back();
        }
        components[size_t(comp_of[size_t(root)])].push_back(i);
    }
    // Deterministic order: by the smallest voxel index of each object.
    for (auto& c : components) std::sort(c.begin(), c.end());
    std::sort(components.begin(), components.end(),
              [](const std::vector<int>& a, const std::vector<int>& b) { return a[0] < b[0]; });
}

void describe_object(const ScanPoints& scan, const VoxelSet& set, Object& obj) {
    const float inf = std::numeric_limits<float>::infinity();
    obj.min = Eigen::Vector3f(inf, inf, inf);
    obj.max = -obj.min;
    obj.points = 0;
    obj.range_min = inf;
    obj.range_max = 0;
    obj.el_min = inf;
    obj.el_max = -inf;
    obj.row_min = scan.h;
    obj.row_max = -1;
    Eigen::Vector3d sum(0, 0, 0);
    for (int vi : obj.voxels) {
        const SuperVoxel& v = set.voxels[size_t(vi)];
        obj.min = obj.min.cwiseMin(v.min);
        obj.max = obj.max.cwiseMax(v.max);
        sum += v.mean.cast<double>() * v.count;
        obj.points += v.count;
    }
    obj.centroid = (sum / std::max(obj.points, 1)).cast<float>();
    obj.height = obj.max.z() - obj.min.z();
    // Oriented extents on the ground plane (a person walking diagonally is not wider).
    Eigen::Matrix2f cov = Eigen::Matrix2f::Zero();
    const float az_c = std::atan2(obj.centroid.y(), obj.centroid.x());
    float az_lo = 0, az_hi = 0;
    for (int vi : obj.voxels) {
        const SuperVoxel& v = set.voxels[size_t(vi)];
        for (int k = 0; k < v.count; ++k) {
            const int p = set.members[size_t(v.first + k)];
            const Eigen::Vector2f d(scan.x[p] - obj.centroid.x(), scan.y[p] - obj.centroid.y());
            cov.noalias() += d * d.transpose();
            const float r = scan.range_m[p];
            obj.range_min = std::min(obj.range_min, r);
            obj.range_max = std::max(obj.range_max, r);
            const float el = std::asin(std::clamp(scan.z[p] / r, -1.f, 1.f));
            obj.el_min = std::min(obj.el_min, el);
            obj.el_max = std::max(obj.el_max, el);
            obj.row_min = std::min(obj.row_min, p / std::max(scan.w, 1));
            obj.row_max = std::max(obj.row_max, p / std::max(scan.w, 1));
            const float da = wrap_angle(std::atan2(scan.y[p], scan.x[p]) - az_c);
            az_lo = std::min(az_lo, da);
            az_hi = std::max(az_hi, da);
        }
    }
    obj.az_centre = wrap_angle(az_c + 0.5f * (az_lo + az_hi));
    obj.az_half = 0.5f * (az_hi - az_lo);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2f> es(cov);
    const Eigen::Vector2f major = es.eigenvectors().col(1), minor = es.eigenvectors().col(0);
    float a_lo = inf, a_hi = -inf, b_lo = inf, b_hi = -inf;
    for (int vi : obj.voxels) {
        const SuperVoxel& v = set.voxels[size_t(vi)];
        for (int k = 0; k < v.count; ++k) {
            const int p = set.members[size_t(v.first + k)];
            const Eigen::Vector2f d(scan.x[p], scan.y[p]);
            const float a = d.dot(major), b = d.dot(minor);
            a_lo = std::min(a_lo, a);
            a_hi = std::max(a_hi, a);
            b_lo = std::min(b_lo, b);
            b_hi = std::max(b_hi, b);
        }
    }
    obj.width = std::max(a_hi - a_lo, b_hi - b_lo);
    obj.length = std::min(a_hi - a_lo, b_hi - b_lo);
}

void make_objects(const ScanPoints& scan, const VoxelSet& set, const ScanGeometry& geom,
                  const SegmentationParams& params, std::vector<Object>& objects) {
    std::vector<std::vector<int>> comps;
    segment(set, geom, params, comps);
    objects.clear();
    objects.resize(comps.size());
    for (size_t i = 0; i < comps.size(); ++i) {
        objects[i].voxels = std::move(comps[i]);
        describe_object(scan, set, objects[i]);
    }
    split_by_heads(scan, set, params, objects);
}

}  // namespace persontrack::perception
