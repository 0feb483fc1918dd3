// What the pipeline returns for one scan: the tracks, timings, and optional debug detail.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace persontrack::perception {

enum class TrackState { Tentative, Confirmed, Coasting };
const char* to_string(TrackState state);

struct TrackOutput {
    uint32_t id = 0;
    TrackState state = TrackState::Tentative;
    float x = 0, y = 0, z = 0;  // centre, metres, sensor frame
    float vx = 0, vy = 0;       // m/s
    float width = 0, length = 0, height = 0;
    int points = 0;
    int age = 0;     // scans since creation
    int missed = 0;  // consecutive scans without a person match
};

struct StageTimings {  // milliseconds
    double voxelize = 0, background = 0, segmentation = 0, classification = 0, tracking = 0,
           total = 0;
};

struct FrameResult {
    uint16_t frame_id = 0;
    uint64_t sensor_time_ns = 0;
    bool background_ready = false;      // false while the model is being built/calibrated
    std::vector<TrackOutput> tracks;    // confirmed (and coasting) tracks
    std::vector<TrackOutput> tentative; // filled only when requested in the params
    StageTimings timings;
    int moving_points = 0;
    int moving_voxels = 0;
    int objects = 0;
};

}  // namespace persontrack::perception
