// Every number of the method, with the thesis's values as defaults (see config/persontrack.yaml).
#pragma once

#include <string>

namespace persontrack::perception {

struct VoxelParams {
    float radius = 0.2f;          // r: voxels span at most 2r = 0.4 m
    int min_points = 3;           // minimum density of a moving voxel
    float ground_normal_z = 0.9f; // |n_z| above this near the floor marks ground
};

struct BackgroundParams {
    int calibration_scans = 4;  // scans after the first that refine the model
};

struct ClassifierParams {
    float max_height = 2.3f;
    float min_height = 0.4f;
    float max_width = 1.8f;
    float normals_share = 0.72f;  // mean |n_x| or |n_y| above this votes background
    float shape_weight = 1.0f, normals_weight = 1.0f, shadow_weight = 1.0f;
};

struct TrackerParams {
    int confirm_hits = 3;     // Track Threshold
    int confirm_window = 3;   // scans allowed to reach it
    float gate_m = 0.5f;      // max inter-scan translation at 10 Hz, scaled by frame period
    int max_missed = 20;
    int history = 30;
    float recover_gate_m = 0.5f;
    float roi_radius_m = 0.8f;
};

struct PipelineParams {
    std::string preset = "default";  // "default" or "paper"
    float frame_period_s = 0.1f;     // from the sensor mode
    VoxelParams voxel;
    BackgroundParams background;
    ClassifierParams classifier;
    TrackerParams tracker;
    bool report_tentative = false;
};

// "paper" reproduces the method as written; "default" is the best-measured configuration.
PipelineParams preset_params(const std::string& name);

}  // namespace persontrack::perception
