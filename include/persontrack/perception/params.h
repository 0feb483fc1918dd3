// Every number of the method, with the thesis's values as defaults (see config/persontrack.yaml).
// Field names are the keys of the `pipeline:` YAML section (e.g. pipeline.voxel.radius); keep them.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "persontrack/perception/view_motion.h"

namespace persontrack::perception {

// Where a track is expected next: its last shift per scan (the thesis), a least-squares fit over
// its kept states, or a constant-velocity Kalman filter.
enum class Prediction { Shift, History, Kalman };
// Tracks to person objects: greedy global nearest neighbour (the thesis) or optimal (Hungarian).
enum class Assignment { Gnn, Hungarian };

// One enum <-> name table per option (params.cpp): the names are the config's values.
template <typename E>
using NameTable = std::vector<std::pair<E, const char*>>;
const NameTable<Prediction>& prediction_names();
const NameTable<Assignment>& assignment_names();

template <typename E>
const char* to_string(const NameTable<E>& table, E value) {
    for (const auto& [v, name] : table)
        if (v == value) return name;
    return "unknown";
}
template <typename E>
std::optional<E> from_string(const NameTable<E>& table, const std::string& name) {
    for (const auto& [v, n] : table)
        if (name == n) return v;
    return std::nullopt;
}
// The table of an option's enum type, for generic code: names_of(E{}).
inline const NameTable<Prediction>& names_of(Prediction) { return prediction_names(); }
inline const NameTable<Assignment>& names_of(Assignment) { return assignment_names(); }
inline const char* to_string(Prediction v) { return to_string(prediction_names(), v); }
inline const char* to_string(Assignment v) { return to_string(assignment_names(), v); }

struct VoxelParams {
    float radius = 0.2f;     // m, r: a voxel holds points within r of its search point (<= 2r)
    int min_points = 3;      // points, minimum density of a moving voxel (Alg. 2)
    // Far away a voxel's 2r x 2r square holds fewer pixels than min_points: the minimum is then
    // that many pixels (at least 1) times this share; 0 = min_points at every range (issue 14).
    float min_points_pixel_share = 1.0f;
    float min_range = 0.3f;  // m, returns closer than this (sensor mount, dust) are ignored
    float ground_normal_z = 0.9f;  // |n_z| above this (near the floor) marks a ground voxel
    float ground_max_height =
        0.3f;                  // m above the estimated floor within which flat voxels are ground
    float floor_band = 0.06f;  // m above the floor where any voxel is ground (noisy normals)
};

// Mixed pixels at depth edges (mixed_pixels.h): a range inside a step's gap is no surface.
struct MixedPixelParams {
    bool enabled = true;          // on the scans that build the background model
    bool while_tracking = false;  // also on every scan after (cuts slivers of hidden persons)
    float step_min_m = 0.3f;  // m, a depth step is more than this (a link gap: closer joins anyway)
    float step_share = 0.05f;  // and more than this share of the range
};

struct BackgroundParams {
    int calibration_scans = 4;  // scans after the first that refine the model (4.2.1)
    float radius_factor =
        2.0f;  // points within radius_factor * r of a background voxel centre are static
    bool retire_see_through = true;  // drop background voxels that the sensor now sees through
    float see_through_margin =
        0.4f;  // m, range beyond a voxel's own range that counts as seen-through
    float see_through_share = 0.6f;  // share of a voxel's pixels seen through in one scan
    int retire_scans = 5;            // consecutive seen-through scans before the voxel is retired
    int absorb_static_scans = 10;  // scans a moving voxel must stay put (no track near) to join the
                                   // model, e.g. a wall revealed from a start-up shadow; 0 = never
    float absorb_tolerance = 0.05f;  // m, range change per scan still counted as "put"
    // A track born after the model is ready that stays within unmoved_radius of its birthplace
    // this long is a revealed surface, not a person: its object joins the model. 0 = never.
    float absorb_unmoved_track_s = 2.0f;
    float unmoved_radius = 0.3f;  // m
    // The span over which a track's centre is smoothed before unmoved_radius applies (a static
    // thing seen in fragments jitters by more than that radius scan to scan). 0 = raw centre.
    float unmoved_smoothing_s = 0.75f;
    // A track seen since start-up that stays within unmoved_radius this long is taken for a
    // person-sized thing (coat stand, plant, a pillar cut by the view): persons standing from
    // start-up are tracked this long, and again once they walk. 0 = never (issue 14).
    float absorb_startup_unmoved_s = 10.0f;
    // Persons walk into view: a track born after start-up is not reported before it has moved
    // hold_unmoved_radius from where it appeared (a revealed corner's centroid jitters less:
    // up to ~0.2 m when persons pass in front of it; a walker is past that when confirmed).
    bool hold_unmoved_new_tracks = true;
    float hold_unmoved_radius = 0.2f;  // m
    // On a levelled view (a tilted sensor, issue 14) a floor voxel makes static only the points
    // within this height of its centre (or of its own farthest point), not its whole
    // radius_factor * r sphere: that swallowed the lower 0.4 m of persons on the floor. 0 = sphere.
    float floor_cover_m = 0.1f;
};

struct SegmentationParams {
    float link_margin = 0.1f;  // m added to w_D (eq. 4.1) so voxels separated by one beam gap link
    float link_gap_beams = 1.3f;          // beam spacings at the voxel's range also added to w_D
    float link_max_gap = 0.4f;            // m, cap of that beam-gap allowance (far, sparse voxels)
    float intensity_min_sigma = 8.0f;     // signal counts, floor of sqrt(w_I) (single-point voxels)
    float reflectivity_min_sigma = 4.0f;  // reflectivity units, floor of sqrt(w_R)
    bool use_intensity = true;            // apply eq. 4.2
    bool use_reflectivity = true;         // apply eq. 4.3
    // Persons side by side chain into one object; split it into one object per head.
    bool split_persons = true;
    float split_min_width = 0.7f;        // m, only objects wider than one person are split
    float split_min_length = 0.1f;       // m, and with a body's depth (walls have none)
    float split_head_band = 0.45f;       // m below the object's top where heads are looked for
    float split_head_separation = 0.3f;  // m, closest two heads
    float split_head_dip = 0.2f;         // m the top heights must dip between two heads
    // A person against a desk or beside a cart chains into one object too long for a person;
    // an object that is no person gives up the column around its top if the rest is low.
    bool split_furniture = true;
    float furniture_column_radius = 0.35f;  // m around the top's ground position
    float furniture_rise = 0.5f;            // m the top must rise above the rest of the object
};

struct ClassifierParams {
    float max_height = 2.3f;          // m, tallest person
    float min_height = 1.0f;          // m, shortest upright person
    float min_height_clipped = 0.5f;  // m, the same for a person cut off by the field of view
    // m, least height of a person cut off by the field of view where the view at its range
    // shows less than min_height_clipped of a person (a head under a narrow view, issue 14)
    float min_height_visible = 0.12f;
    // Beam gaps at the object's range taken off min_height (never below min_height_clipped):
    // a sparse or short person's top and feet fall between beams (issue 14). 0 = fixed.
    float height_slack_beams = 1.0f;
    float max_width = 1.8f;           // m, arms fully extended
    float max_length = 1.0f;          // m, the short horizontal side of a person
    float max_aspect = 1.2f;          // width may exceed height at most by this factor
    int min_points = 8;               // points, objects smaller than this vote background by shape
    float max_floor_gap = 0.6f;   // m a person's lowest point may float above the lowest visible
                                  // floor (0 = no check): lamps, shelves, treetops are no persons
    float normals_share = 0.72f;  // mean |n_x| or |n_y| share above this votes background
    bool normals_rotation_invariant = true;  // measure the share along the object's own wall axis
    // With rotation invariance a coherent-normal object is a wall only if it is also flat: the RMS
    // of its voxel means off their best plane is below both of these (0 disables one).
    float wall_plane_rms = 0.05f;  // m, absolute
    float wall_flatness = 0.012f;  // relative to the object's width (a person is ~0.03)
    bool shadow = true;            // run the shadow voter
    float shadow_overlap =
        0.5f;  // share of an object's azimuth span inside a closer object's shadow
    float shadow_margin_deg = 1.0f;  // deg widening the occluder's angular span
    // Vote weights. Shadow at half: a person half hidden behind another still counts when shape
    // says person and normals do not object (the paper weighs all three alike).
    float shape_weight = 1.0f, normals_weight = 1.0f, shadow_weight = 0.5f;
};

struct TrackerParams {
    int confirm_hits = 3;         // Track Threshold: consecutive person classifications to confirm
    int confirm_window = 3;       // scans a tentative track may take to reach it, then dropped
    float gate_m = 0.5f;          // m, max inter-scan translation at 10 Hz, scaled by frame period
    int max_missed = 20;          // scans without a person match before a track is deleted
    int history = 30;             // past states kept per track
    float recover_gate_m = 0.5f;  // m, gate around the constant-velocity prediction (Alg. 3)
    float roi_radius_m = 0.8f;  // m, sphere around each predicted centre fed to movement detection
    // Looser person conditions of recover by distance (Alg. 3, line 6).
    float recover_max_height = 2.4f, recover_max_width = 2.0f, recover_max_length = 1.5f;  // m
    float recover_min_height = 0.3f;                                                       // m
    int recover_min_points = 5;
    // Future-work options (thesis ch. 6), named; "paper" preset keeps the method as written.
    // Defaults (measured best over the suite, tools/scenarios/RESULTS.md): constant-velocity
    // Kalman prediction, hungarian assignment, growing gate, recovery moving the centre, occlusion
    // coasting. The prediction is "shift" (last shift), "history" (fit over kept states) or
    // "kalman"; the assignment is "gnn" or "hungarian".
    Prediction prediction = Prediction::Kalman;
    Assignment assignment = Assignment::Hungarian;
    bool gate_grows_with_missed = true;  // gate scales with (missed + 1), capped at 3x
    bool recover_updates_centre = true;  // a recovered object also moves the track (damped)
    bool coast_occluded = true;      // a missed track hidden behind something closer does not age
    int max_coast = 30;              // scans a hidden track may coast on top of max_missed
    float max_extrapolate_s = 2.0f;  // s of constant velocity a prediction adds at most; 0 = no cap
    // A confirmed track missed for more scans than this is reported "coasting" (kept, but not
    // seen now) instead of "confirmed"; -1 reports every live confirmed track as confirmed.
    int report_missed = 2;
    bool report_predicted = true;  // a missed track is reported where it is predicted to be
    float kalman_accel = 2.0f;     // m/s^2, process noise of the constant-velocity Kalman filter
    float kalman_meas = 0.08f;     // m, measurement noise of a person centroid
    // Re-identification: a track confirmed within revive_radius_m of where a lost track was last
    // seen, at most revive_s after it was deleted and within revive_height_m of its mean height,
    // continues the lost track's id. 0 s turns it off.
    float revive_s = 15.0f;
    float revive_radius_m = 2.0f;
    float revive_height_m = 0.2f;  // 0 = any height
    // A confirmed track unmatched this long (hidden where the person vanished) is revived like a
    // lost one: the new track takes its id and it goes. 0 = only deleted tracks are revived.
    float revive_stale_s = 2.0f;
    // Such a hidden track is revived farther than revive_radius_m when it was unseen long enough
    // for a person walking at this speed to get there (behind the occluder, they walked on).
    float revive_speed_mps = 1.2f;
    // A track missed last scan also matches persons near where it was last seen, not only near
    // its prediction: a hidden person may have stopped or turned back.
    bool match_last_seen = true;
};

// A tilted sensor: perceive in the gravity-aligned frame of its estimated pitch and roll
// (level_frame.h, issue 14).
struct LevelParams {
    bool enabled = true;         // perceive in the gravity-aligned frame of the estimated tilt
    float min_tilt_deg = 1.0f;   // a smaller tilt is taken as level: the scan is used as it is
    bool use_imu = true;         // gravity from the accelerometer when IMU packets arrive
    bool use_floor = true;       // else from the floor plane of the first scan
    int imu_min_samples = 5;     // still accelerometer samples needed (100 Hz)
    float imu_still_dps = 2.0f;  // gyro magnitude under which a sample counts as still
    // Tracks in the level frame (z up, x the sensor's x on the floor, same origin) instead of
    // the sensor frame.
    bool level_frame_tracks = false;
};

struct PipelineParams {
    std::string preset = "default";  // "default" or "paper"
    float frame_period_s = 0.1f;     // s, from the sensor mode (0.05 at 20 Hz)
    MixedPixelParams mixed_pixels;
    VoxelParams voxel;
    BackgroundParams background;
    SegmentationParams segmentation;
    ClassifierParams classifier;
    TrackerParams tracker;
    bool report_tentative = false;            // also fill FrameResult::tentative
    bool roi_skip_background_surface = true;  // ROIs add points in front of the background only
    float roi_surface_margin = 0.15f;  // m a ROI point must lie in front of the background surface
    bool debug = false;            // fill FrameResult::debug (objects, voxels, votes, point labels)
    ViewMotionParams view_motion;  // telling that the sensor itself moves (view_motion.h)
    LevelParams level;             // the gravity-aligned frame of a tilted sensor (level_frame.h)
};

// "paper" reproduces the method as written; "default" is the best-measured configuration.
// Unknown names throw std::invalid_argument naming the preset.
PipelineParams preset_params(const std::string& name);

}  // namespace persontrack::perception
