// Background model (thesis 4.2.1) with an O(1) per-point test for background subtraction (4.2.2).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "persontrack/perception/params.h"
#include "persontrack/perception/scan_geometry.h"
#include "persontrack/perception/scan_points.h"
#include "persontrack/perception/supervoxel.h"

namespace persontrack::perception {

struct BackgroundVoxel {
    Eigen::Vector3f centre{0, 0, 0};
    int pixels = 0;  // member pixels owned at creation (for see-through checks)
    bool retired = false;
};

class BackgroundModel {
public:
    void clear();
    bool empty() const { return live_ == 0; }
    int size() const { return live_; }
    // Adds the chosen voxels of a scan (`which` indexes set.voxels) and the intervals they cover.
    void add(const ScanPoints& scan, const ScanGeometry& geom, const VoxelSet& set,
             const std::vector<int>& which, const BackgroundParams& bp, const VoxelParams& vp);
    // Recomputes every per-pixel range interval: a pixel's ray is static where it passes within
    // radius_factor * r of a live background voxel centre.
    void rebuild(const ScanGeometry& geom, const BackgroundParams& bp, const VoxelParams& vp);
    // True if a return at `range` on pixel p lies within 2r of some background voxel (Alg. 2).
    bool is_background(int p, float range) const {
        const Slot& s = slots_[size_t(p)];
        return (range >= s.lo[0] && range <= s.hi[0]) || (range >= s.lo[1] && range <= s.hi[1]);
    }
    // Range of the background surface seen on pixel p at creation, 0 if none.
    float surface_range(int p) const {
        return owner_range_.empty() ? 0.f : owner_range_[size_t(p)];
    }
    // Counts pixels now seen through (longer range or no return) per voxel and retires voxels seen
    // through for bp.retire_scans scans in a row. Returns how many were retired (model rebuilt).
    int retire_see_through(const ScanPoints& scan, const ScanGeometry& geom,
                           const BackgroundParams& bp, const VoxelParams& vp);
    const std::vector<BackgroundVoxel>& voxels() const { return voxels_; }

private:
    struct Slot {
        float lo[2] = {1, 1}, hi[2] = {0, 0};  // empty intervals
    };
    void add_interval(Slot& s, float lo, float hi);
    // Adds voxel i's intervals to the pixels of its window (only to marked ones if mark given).
    void cover(const ScanGeometry& geom, size_t i, float rho, const std::vector<uint8_t>* mark);
    // Recomputes the pixels around the given (retired) voxels from the live voxels near them.
    void rebuild_around(const ScanGeometry& geom, const std::vector<size_t>& changed, float rho);

    std::vector<BackgroundVoxel> voxels_;
    std::vector<Slot> slots_;
    std::vector<int32_t> owner_;            // per pixel: background voxel whose member it was, -1
    std::vector<float> owner_range_;        // per pixel: its range then
    std::vector<uint16_t> through_, seen_;  // per voxel counts in the current scan
    std::vector<uint8_t> streak_;
    std::vector<int> seeds_;                    // per voxel: the centre pixel
    std::vector<float> dir_x_, dir_y_, dir_z_;  // pixel rays of the sensor
    int live_ = 0;
    int w_ = 0, h_ = 0;
};

}  // namespace persontrack::perception
