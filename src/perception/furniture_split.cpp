// The column of a person rising above the furniture it touches.
#include "persontrack/perception/furniture_split.h"

#include <limits>

namespace persontrack::perception {

bool split_rising_column(const ScanPoints& scan, const VoxelSet& set, const Object& obj,
                         const SegmentationParams& p, Object& column, Object& rest) {
    if (obj.voxels.size() < 2) return false;
    // The top's ground position: mean of the voxels reaching into the head band.
    const float top = obj.max.z();
    Eigen::Vector2f head(0, 0);
    int in_band = 0;
    for (int vi : obj.voxels) {
        const SuperVoxel& v = set.voxels[size_t(vi)];
        if (v.max.z() < top - p.split_head_band) continue;
        head += v.mean.head<2>();
        ++in_band;
    }
    head /= float(in_band);
    Object c, r;
    float rest_top = -std::numeric_limits<float>::infinity();
    const float r2 = p.furniture_column_radius * p.furniture_column_radius;
    for (int vi : obj.voxels) {
        const SuperVoxel& v = set.voxels[size_t(vi)];
        if ((v.centre.head<2>() - head).squaredNorm() <= r2) {
            c.voxels.push_back(vi);
        } else {
            r.voxels.push_back(vi);
            rest_top = std::max(rest_top, v.max.z());
        }
    }
    if (c.voxels.empty() || r.voxels.empty() || rest_top > top - p.furniture_rise) return false;
    describe_object(scan, set, c);
    describe_object(scan, set, r);
    column = std::move(c);
    rest = std::move(r);
    return true;
}

void split_furniture(const ScanPoints& scan, const VoxelSet& set, const SegmentationParams& seg,
                     const ClassifierParams& cls, const GroundContext& ground,
                     std::vector<Object>& objects) {
    if (!seg.split_furniture) return;
    const size_t n = objects.size();
    for (size_t i = 0; i < n; ++i) {
        // Only the shape voter votes "person", so a shape-rejected object is no person.
        if (shape_vote(objects[i], cls, ground) > 0) continue;
        Object column, rest;
        if (!split_rising_column(scan, set, objects[i], seg, column, rest)) continue;
        if (shape_vote(column, cls, ground) < 0) continue;
        objects[i] = std::move(column);
        objects.push_back(std::move(rest));
    }
}

}  // namespace persontrack::perception
