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

// Where the sensor's tilt came from (level_frame.h): the IMU's accelerometer, the floor of the
// first scan, or nowhere yet.
enum class TiltSource { None, Imu, Floor };
const char* to_string(TiltSource source);

// The tilt the pipeline perceives with; pitch positive tips the sensor's +x down (the
// simulator's sensor.pitch), roll positive lifts +y (sensor.roll).
struct Tilt {
    TiltSource source = TiltSource::None;
    float pitch_deg = 0, roll_deg = 0;
    bool applied = false;  // the scan is levelled (tilt at least pipeline.level.min_tilt_deg)
};

struct StageTimings {  // milliseconds
    double voxelize = 0, background = 0, segmentation = 0, classification = 0, tracking = 0,
           total = 0;
    double view_motion = 0;  // the view-motion check on the whole range image, before the stages
    double upkeep = 0;       // after tracking: unmoved tracks into the model, held tracks, frame
    double background_build = 0;      // model creation/calibration work in this scan (0 afterwards)
    double background_build_cpu = 0;  // the creation's CPU time on its thread (first scan only)
};

// Per-pixel label of the debug output (destaggered image order).
enum class PointLabel : uint8_t { None = 0, Background = 1, Moving = 2, Person = 3, Ground = 4 };

// One weak classifier's opinion: +1 person, -1 background, 0 abstains.
struct Votes {
    int shape = 0, normals = 0, shadow = 0;
    float person_score = 0, background_score = 0;
    float normal_share = 0;  // the largest horizontal normal share seen by the normals voter
    float plane_rms = 0;     // m, spread of the voxel means about the object's best plane
};

struct DebugVoxel {
    float x = 0, y = 0, z = 0;     // centre (search point)
    float sx = 0, sy = 0, sz = 0;  // dimensions, m
    float nx = 0, ny = 0, nz = 0;  // normal
    int points = 0;
    int object = -1;  // index into DebugFrame::objects, -1 if in none
};

struct DebugObject {
    float x = 0, y = 0, z = 0;  // centroid
    float width = 0, length = 0, height = 0;
    float min_x = 0, min_y = 0, min_z = 0, max_x = 0, max_y = 0, max_z = 0;  // its points' bounds
    int points = 0;
    Votes votes;
    bool person = false;
    int track_id = 0;         // 0 when not assigned
    std::vector<int> voxels;  // indices into DebugFrame::voxels
};

struct DebugFrame {
    std::vector<DebugVoxel> voxels;
    std::vector<DebugObject> objects;
    std::vector<PointLabel> point_labels;  // h * w, empty unless debug
    int w = 0, h = 0;
};

struct FrameResult {
    uint32_t frame_id = 0;
    uint64_t sensor_time_ns = 0;
    bool background_ready = false;       // false while the model is being built/calibrated
    std::vector<TrackOutput> tracks;     // confirmed (and coasting) tracks
    std::vector<TrackOutput> tentative;  // filled only when requested in the params
    StageTimings timings;
    int moving_points = 0;
    int moving_voxels = 0;
    int objects = 0;
    int persons = 0;            // objects classified person this scan
    int background_voxels = 0;  // size of the background model
    bool view_moving = false;   // the sensor's view moves: no tracks until it is still again
    int view_moves = 0;         // times the view began to move since the start
    Tilt tilt;                  // estimated when the background was built
    DebugFrame debug;           // filled only when PipelineParams::debug
};

}  // namespace persontrack::perception
