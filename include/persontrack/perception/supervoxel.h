// Super-voxels (thesis 4.1, Algorithm 1): radius-neighbour voxels of at most 2r with point
// statistics.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "persontrack/perception/params.h"
#include "persontrack/perception/scan_geometry.h"
#include "persontrack/perception/scan_points.h"

namespace persontrack::perception {

struct SuperVoxel {
    int seed = -1;  // pixel of the search point, which is the voxel centre (Alg. 1 line 4)
    Eigen::Vector3f centre{0, 0, 0};             // the search point
    Eigen::Vector3f mean{0, 0, 0};               // mean of its points
    Eigen::Vector3f min{0, 0, 0}, max{0, 0, 0};  // bounds of its points
    Eigen::Vector3f normal{0, 0, 0};             // unit PCA normal; zero with fewer than 3 points
    int count = 0;
    float mean_signal = 0, var_signal = 0;  // "intensity" in the thesis
    float mean_refl = 0, var_refl = 0;
    float range = 0;  // of the search point, m
    int first = 0;    // its pixels are members[first, first + count)
    bool ground = false;
    bool sparse = false;  // under the minimum density: kept for the background, not segmented

    Eigen::Vector3f dims() const { return max - min; }
    Eigen::Vector3f box_centre() const { return (max + min) * 0.5f; }
};

struct VoxelSet {
    std::vector<SuperVoxel> voxels;
    std::vector<int> members;  // pixel indices, grouped per voxel
    void clear() {
        voxels.clear();
        members.clear();
    }
};

// Scratch memory reused across scans so voxelization allocates nothing in steady state.
struct VoxelScratch {
    std::vector<int32_t> owner;  // per pixel: voxel id, -1 free, -2 not a candidate
    std::vector<int> pending;    // candidate pixels
};

// Voxelizes the candidate pixels (all valid returns when `candidates` is null) of the scan.
// The neighbour search visits only the rows/columns that can hold a point within r of the
// search point (its range and the angular resolution bound them), instead of a kd-tree.
void voxelize(const ScanPoints& scan, const ScanGeometry& geom, const VoxelParams& params,
              const std::vector<int>* candidates, VoxelScratch& scratch, VoxelSet& out);

// Pixels of valid returns within `radius` of pixel `seed` found through the image window;
// exposed so tests can compare the window search with a brute-force radius search.
void window_neighbours(const ScanPoints& scan, const ScanGeometry& geom, int seed, float radius,
                       std::vector<int>& out);

// Fills SuperVoxel statistics (bounds, means, variances, normal) from its member pixels.
void compute_voxel_stats(const ScanPoints& scan, const int* pixels, int n, SuperVoxel& v);

// Height of the floor (sensor frame z, m) from the flat voxels below the sensor; NaN if none.
float estimate_floor_z(const VoxelSet& set, const VoxelParams& params);

// Flags ground voxels: flat and low over the floor, or inside the floor band.
void mark_ground(VoxelSet& set, float floor_z, const VoxelParams& params);

}  // namespace persontrack::perception
