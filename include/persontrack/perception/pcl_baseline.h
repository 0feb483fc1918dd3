// What a user would write instead with PCL: VoxelGrid 0.1 m + EuclideanClusterExtraction 0.2 m
// over every full scan. Kept out of the pipeline; `persontrack bench --baseline` times it.
#pragma once

#include "persontrack/perception/scan_points.h"

namespace persontrack::perception {

struct BaselineParams {
    float leaf_m = 0.1f;       // VoxelGrid leaf size
    float tolerance_m = 0.2f;  // cluster tolerance
    int min_cluster = 10;      // points per cluster (after downsampling)
    int max_cluster = 100000;
};

struct BaselineResult {
    int input_points = 0;
    int downsampled_points = 0;
    int clusters = 0;
};

BaselineResult run_pcl_baseline(const ScanPoints& scan, const BaselineParams& params = {});

}  // namespace persontrack::perception
