// Splitting merged persons by their heads.
#include "persontrack/perception/object_split.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace persontrack::perception {

namespace {
constexpr float kCell = 0.1f;       // m, top-height map resolution
constexpr int kMaxCells = 60;       // per side: objects over 6 m are no group of persons
constexpr int kPeakRadius = 2;      // cells: a head is the highest point within 0.2 m
constexpr float kEndClear = 0.15f;  // m near either head not searched for the dip (the head itself)

struct TopMap {
    Eigen::Vector2f origin{0, 0};
    int nx = 0, ny = 0;
    std::vector<float> top;  // max z per cell, -inf where empty
    float at(int ix, int iy) const {
        if (ix < 0 || iy < 0 || ix >= nx || iy >= ny)
            return -std::numeric_limits<float>::infinity();
        return top[size_t(iy) * nx + ix];
    }
    Eigen::Vector2i cell_of(const Eigen::Vector2f& q) const {
        return Eigen::Vector2i(int((q.x() - origin.x()) / kCell),
                               int((q.y() - origin.y()) / kCell));
    }
};

bool make_top_map(const ScanPoints& scan, const VoxelSet& set, const Object& obj, TopMap& m) {
    m.origin = obj.min.head<2>();
    m.nx = int((obj.max.x() - obj.min.x()) / kCell) + 1;
    m.ny = int((obj.max.y() - obj.min.y()) / kCell) + 1;
    if (m.nx > kMaxCells || m.ny > kMaxCells) return false;
    m.top.assign(size_t(m.nx) * m.ny, -std::numeric_limits<float>::infinity());
    for (int vi : obj.voxels) {
        const SuperVoxel& v = set.voxels[size_t(vi)];
        for (int k = 0; k < v.count; ++k) {
            const int p = set.members[size_t(v.first + k)];
            const Eigen::Vector2i c = m.cell_of(Eigen::Vector2f(scan.x[p], scan.y[p]));
            const int ix = std::clamp(c.x(), 0, m.nx - 1), iy = std::clamp(c.y(), 0, m.ny - 1);
            float& t = m.top[size_t(iy) * m.nx + ix];
            t = std::max(t, scan.z[p]);
        }
    }
    return true;
}

// Lowest top height on the way from a to b (an empty cell is a gap: -inf).
float dip_between(const TopMap& m, const Eigen::Vector2f& a, const Eigen::Vector2f& b) {
    const float len = (b - a).norm();
    float dip = std::numeric_limits<float>::infinity();
    for (float s = kEndClear; s <= len - kEndClear; s += 0.5f * kCell) {
        const Eigen::Vector2i c = m.cell_of(a + (b - a) * (s / len));
        dip = std::min(dip, m.at(c.x(), c.y()));
    }
    return dip;
}
}  // namespace

std::vector<Eigen::Vector2f> find_heads(const ScanPoints& scan, const VoxelSet& set,
                                        const Object& obj, const SegmentationParams& p) {
    TopMap m;
    if (!make_top_map(scan, set, obj, m)) return {};
    struct Peak {
        Eigen::Vector2f at;
        float z;
    };
    std::vector<Peak> peaks;
    for (int iy = 0; iy < m.ny; ++iy)
        for (int ix = 0; ix < m.nx; ++ix) {
            const float z = m.at(ix, iy);
            if (z < obj.max.z() - p.split_head_band) continue;
            bool highest = true;
            for (int dy = -kPeakRadius; dy <= kPeakRadius && highest; ++dy)
                for (int dx = -kPeakRadius; dx <= kPeakRadius; ++dx)
                    if ((dx || dy) && m.at(ix + dx, iy + dy) > z) highest = false;
            if (highest)
                peaks.push_back({m.origin + Eigen::Vector2f(ix + 0.5f, iy + 0.5f) * kCell, z});
        }
    std::sort(peaks.begin(), peaks.end(), [](const Peak& a, const Peak& b) { return a.z > b.z; });
    std::vector<Peak> heads;
    for (const Peak& c : peaks) {
        bool separate = true;
        for (const Peak& h : heads) {
            const float d = (c.at - h.at).norm();
            if (d < p.split_head_separation ||
                dip_between(m, c.at, h.at) > std::min(c.z, h.z) - p.split_head_dip) {
                separate = false;
                break;
            }
        }
        if (separate) heads.push_back(c);
    }
    std::vector<Eigen::Vector2f> out;
    for (const Peak& h : heads) out.push_back(h.at);
    return out;
}

namespace {
// Replaces objects[i] by one object per seed, each voxel going to the nearest seed.
void split_at(const ScanPoints& scan, const VoxelSet& set,
              const std::vector<Eigen::Vector2f>& seeds, size_t i, std::vector<Object>& objects) {
    std::vector<Object> parts(seeds.size());
    for (int vi : objects[i].voxels) {
        const Eigen::Vector2f c = set.voxels[size_t(vi)].mean.head<2>();
        size_t best = 0;
        for (size_t h = 1; h < seeds.size(); ++h)
            if ((seeds[h] - c).squaredNorm() < (seeds[best] - c).squaredNorm()) best = h;
        parts[best].voxels.push_back(vi);
    }
    bool first = true;
    for (Object& part : parts) {
        if (part.voxels.empty()) continue;
        describe_object(scan, set, part);
        if (first) {
            objects[i] = std::move(part);
            first = false;
        } else {
            objects.push_back(std::move(part));
        }
    }
}

// Flat things (a wall seen through a doorway) have no bodies to split.
bool splittable(const Object& o, const SegmentationParams& p) {
    return o.width > p.split_min_width && o.length >= p.split_min_length;
}
}  // namespace

void split_by_heads(const ScanPoints& scan, const VoxelSet& set, const SegmentationParams& p,
                    std::vector<Object>& objects) {
    if (!p.split_persons) return;
    const size_t n = objects.size();
    for (size_t i = 0; i < n; ++i) {
        if (!splittable(objects[i], p)) continue;
        const std::vector<Eigen::Vector2f> heads = find_heads(scan, set, objects[i], p);
        if (heads.size() >= 2) split_at(scan, set, heads, i, objects);
    }
}

void split_by_tracks(const ScanPoints& scan, const VoxelSet& set, const SegmentationParams& p,
                     const std::vector<Eigen::Vector3f>& predicted, std::vector<Object>& objects) {
    if (!p.split_persons || predicted.size() < 2) return;
    const float margin = 0.15f;  // m: a centre just outside the points still belongs to them
    const size_t n = objects.size();
    for (size_t i = 0; i < n; ++i) {
        const Object& o = objects[i];
        if (!splittable(o, p)) continue;
        std::vector<Eigen::Vector2f> inside;
        for (const auto& c : predicted)
            if (c.x() >= o.min.x() - margin && c.x() <= o.max.x() + margin &&
                c.y() >= o.min.y() - margin && c.y() <= o.max.y() + margin)
                inside.push_back(c.head<2>());
        if (inside.size() >= 2) split_at(scan, set, inside, i, objects);
    }
}

}  // namespace persontrack::perception
