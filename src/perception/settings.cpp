// The table of pipeline settings. Adding one: a field with its default in params.h, a row here;
// the config loader, the YAML reference (tools/gen-config-pipeline) and --settings follow.
#include "persontrack/perception/settings.h"

#include <cstdio>
#include <cstdlib>
#include <type_traits>
#include <utility>

namespace persontrack::perception {

namespace {

constexpr bool kOpen = true;  // lower bound excluded
constexpr double kMax = 1000.0, kLong = 1000000.0;

// The key is the field's path, written once.
#define PT_AT(path)                    \
    +[](PipelineParams & p) -> auto& { \
        return p.path;                 \
    }
#define PT_ROW(path, lo, hi, open, unit, meaning) \
    Setting { #path, PT_AT(path), lo, hi, open, unit, meaning }
#define PT_NUMBER(path, lo, hi, unit, meaning) PT_ROW(path, lo, hi, false, unit, meaning)
#define PT_OPTION(path, meaning) PT_ROW(path, 0, 0, false, "", meaning)

const std::vector<Setting> kSettings = {
    PT_OPTION(mixed_pixels.enabled,
              "Drop mixed pixels from the scans that build the background model: a return alone "
              "inside a depth step's gap along its row (the footprint straddled the edge) is no "
              "surface, and would make open space background"),
    PT_OPTION(mixed_pixels.while_tracking,
              "Also drop them on every scan after the model is built (then one-column slivers "
              "of partly hidden persons go too)"),
    PT_NUMBER(mixed_pixels.step_min_m, 0, kMax, "m", "A depth step is more than this"),
    PT_NUMBER(mixed_pixels.step_share, 0, 1, "", "... and more than this share of the range"),
    PT_ROW(voxel.radius, 0, 5, kOpen, "m",
           "r: a voxel holds the points within r of its search point (so it spans at most 2r)"),
    PT_NUMBER(voxel.min_points, 0, kLong, "points", "Minimum density of a moving voxel (Alg. 2)"),
    PT_NUMBER(voxel.min_points_pixel_share, 0, kMax, "",
              "Far away, where a voxel's 2r x 2r square holds fewer pixels than min_points, the "
              "minimum is that many pixels (at least 1) times this share; 0 = min_points always"),
    PT_NUMBER(voxel.min_range, 0, kMax, "m",
              "Returns closer than this (sensor mount, dust) are ignored"),
    PT_NUMBER(voxel.ground_normal_z, 0, 1, "",
              "|n_z| above this (near the floor) marks a ground voxel"),
    PT_NUMBER(voxel.ground_max_height, 0, kMax, "m",
              "Height above the estimated floor within which flat voxels are ground"),
    PT_NUMBER(voxel.floor_band, 0, kMax, "m",
              "Height above the floor where any voxel is ground (noisy normals)"),

    PT_NUMBER(background.calibration_scans, 0, kLong, "scans",
              "Scans after the first that refine the model (4.2.1)"),
    PT_NUMBER(background.radius_factor, 0, kMax, "",
              "Points within radius_factor * r of a background voxel centre are static"),
    PT_OPTION(background.retire_see_through,
              "Drop background voxels that the sensor now sees through"),
    PT_NUMBER(background.see_through_margin, 0, kMax, "m",
              "Range beyond a voxel's own range that counts as seen-through"),
    PT_NUMBER(background.see_through_share, 0, 1, "",
              "Share of a voxel's pixels seen through in one scan"),
    PT_NUMBER(background.retire_scans, 0, kLong, "scans",
              "Consecutive seen-through scans before the voxel is retired"),
    PT_NUMBER(background.absorb_static_scans, 0, kLong, "scans",
              "Scans a moving voxel must stay put (no track near) to join the model, e.g. a wall "
              "revealed from a start-up shadow; 0 = never"),
    PT_NUMBER(background.absorb_tolerance, 0, kMax, "m",
              "Range change per scan still counted as \"put\""),
    PT_NUMBER(background.absorb_unmoved_track_s, 0, kLong, "s",
              "A track born after the model is ready that stays within unmoved_radius of its "
              "birthplace this long is a revealed surface, not a person: its object joins the "
              "model. 0 = never"),
    PT_NUMBER(background.unmoved_radius, 0, kMax, "m", "The radius of absorb_unmoved_track_s"),
    PT_NUMBER(background.unmoved_smoothing_s, 0, kLong, "s",
              "unmoved_radius applies to the track's centre smoothed over this span, measured "
              "from its mean over the first span (a static thing seen in fragments jumps by "
              "more than the radius scan to scan; a raw jump of twice the radius is a move); a "
              "track unmoved only so is absorbed two spans later. 0 = the raw centre"),
    PT_NUMBER(background.absorb_startup_unmoved_s, 0, kLong, "s",
              "A track seen since start-up that stays within unmoved_radius this long is a "
              "person-sized thing (coat stand, plant, a pillar cut by the view), not a person: "
              "its object joins the model; a person standing from start-up is tracked again once "
              "it walks. 0 = never"),
    PT_OPTION(background.hold_unmoved_new_tracks,
              "Persons walk into view: a track born after start-up is not reported before it has "
              "moved hold_unmoved_radius from where it appeared (a revealed corner's centroid "
              "jitters less: up to ~0.2 m when persons pass in front of it; a walker is past that "
              "when confirmed)"),
    PT_NUMBER(background.hold_unmoved_radius, 0, kMax, "m",
              "The radius of hold_unmoved_new_tracks"),
    PT_NUMBER(background.floor_cover_m, 0, kMax, "m",
              "On a levelled view (a tilted sensor) a floor voxel makes static only the points "
              "within this height of its centre (or of its own farthest point), not its whole "
              "radius_factor * r sphere, which swallowed the lower legs of persons. 0 = sphere"),

    PT_NUMBER(segmentation.link_margin, 0, kMax, "m",
              "Added to w_D (eq. 4.1) so voxels separated by one beam gap link"),
    PT_NUMBER(segmentation.link_gap_beams, 0, kMax, "beam spacings",
              "Beam spacings at the voxel's range also added to w_D"),
    PT_NUMBER(segmentation.link_max_gap, 0, kMax, "m",
              "Cap of that beam-gap allowance (far, sparse voxels)"),
    PT_NUMBER(segmentation.intensity_min_sigma, 0, kMax, "signal counts",
              "Floor of sqrt(w_I) (single-point voxels)"),
    PT_NUMBER(segmentation.reflectivity_min_sigma, 0, kMax, "reflectivity units",
              "Floor of sqrt(w_R)"),
    PT_OPTION(segmentation.use_intensity, "Apply eq. 4.2"),
    PT_OPTION(segmentation.use_reflectivity, "Apply eq. 4.3"),
    PT_OPTION(segmentation.split_persons,
              "Persons side by side chain into one object; split it into one object per head"),
    PT_NUMBER(segmentation.split_min_width, 0, kMax, "m",
              "Only objects wider than one person are split"),
    PT_NUMBER(segmentation.split_min_length, 0, kMax, "m",
              "And only those with a body's depth (walls have none)"),
    PT_NUMBER(segmentation.split_head_band, 0, kMax, "m",
              "Depth below the object's top where heads are looked for"),
    PT_NUMBER(segmentation.split_head_separation, 0, kMax, "m", "Closest two heads"),
    PT_NUMBER(segmentation.split_head_dip, 0, kMax, "m",
              "How far the top heights must dip between two heads"),
    PT_OPTION(segmentation.split_furniture,
              "A person against a desk or beside a cart chains into one object too long for a "
              "person; an object that is no person gives up the column around its top if the rest "
              "is low"),
    PT_NUMBER(segmentation.furniture_column_radius, 0, kMax, "m",
              "Radius of that column around the top's ground position"),
    PT_NUMBER(segmentation.furniture_rise, 0, kMax, "m",
              "How far the top must rise above the rest of the object"),

    PT_NUMBER(classifier.max_height, 0, kMax, "m", "Tallest person"),
    PT_NUMBER(classifier.min_height, 0, kMax, "m", "Shortest upright person"),
    PT_NUMBER(classifier.min_height_clipped, 0, kMax, "m",
              "The same for a person cut off by the field of view"),
    PT_NUMBER(classifier.min_height_visible, 0, kMax, "m",
              "Least height of a person cut off by the field of view where the beams at its "
              "range show less of a person standing on the floor than min_height_clipped (a head "
              "under a narrow view)"),
    PT_NUMBER(classifier.height_slack_beams, 0, kMax, "beam gaps",
              "Beam gaps at the object's range taken off min_height (never below "
              "min_height_clipped): a far or short person's top and feet fall between beams"),
    PT_NUMBER(classifier.max_width, 0, kMax, "m", "Widest person (arms fully extended)"),
    PT_NUMBER(classifier.max_length, 0, kMax, "m", "The short horizontal side of a person"),
    PT_NUMBER(classifier.max_aspect, 0, kMax, "", "Width may exceed height at most by this factor"),
    PT_NUMBER(classifier.min_points, 0, kLong, "points",
              "Objects smaller than this vote background by shape"),
    PT_NUMBER(classifier.max_floor_gap, 0, kMax, "m",
              "How far a person's lowest point may float above the lowest visible floor (0 = no "
              "check): lamps, shelves, treetops are no persons"),
    PT_NUMBER(classifier.normals_share, 0, 1, "",
              "Mean |n_x| or |n_y| share above this votes background"),
    PT_OPTION(classifier.normals_rotation_invariant,
              "Measure the share along the object's own wall axis"),
    PT_NUMBER(classifier.wall_plane_rms, 0, kMax, "m",
              "With rotation invariance a coherent-normal object is a wall only if it is also "
              "flat: the RMS of its voxel means off their best plane is below this and "
              "wall_flatness (0 disables one)"),
    PT_NUMBER(classifier.wall_flatness, 0, kMax, "",
              "The same relative to the object's width (a person is ~0.03)"),
    PT_OPTION(classifier.shadow, "Run the shadow voter"),
    PT_NUMBER(classifier.shadow_overlap, 0, kMax, "",
              "Share of an object's azimuth span inside a closer object's shadow"),
    PT_NUMBER(classifier.shadow_margin_deg, 0, kMax, "deg",
              "Widening of the occluder's angular span"),
    PT_NUMBER(classifier.shape_weight, 0, kMax, "", "Weight of the shape vote"),
    PT_NUMBER(classifier.normals_weight, 0, kMax, "", "Weight of the normals vote"),
    PT_NUMBER(classifier.shadow_weight, 0, kMax, "",
              "Weight of the shadow vote. At half, a person half hidden behind another still "
              "counts when shape says person and normals do not object (the paper weighs all "
              "three alike)"),

    PT_NUMBER(tracker.confirm_hits, 1, kLong, "scans",
              "Track Threshold: consecutive person classifications to confirm"),
    PT_NUMBER(tracker.confirm_window, 1, kLong, "scans",
              "Scans a tentative track may take to reach it, then dropped"),
    PT_ROW(tracker.gate_m, 0, 100, kOpen, "m",
           "Max inter-scan translation at 10 Hz, scaled by frame period"),
    PT_NUMBER(tracker.max_missed, 0, kLong, "scans",
              "Scans without a person match before a track is deleted"),
    PT_NUMBER(tracker.history, 1, kLong, "", "Past states kept per track"),
    PT_NUMBER(tracker.recover_gate_m, 0, kMax, "m",
              "Gate around the constant-velocity prediction (Alg. 3)"),
    PT_NUMBER(tracker.roi_radius_m, 0, kMax, "m",
              "Sphere around each predicted centre fed to movement detection"),
    PT_NUMBER(tracker.recover_max_height, 0, kMax, "m",
              "Looser person conditions of recover by distance (Alg. 3, line 6): tallest"),
    PT_NUMBER(tracker.recover_max_width, 0, kMax, "m", "... widest"),
    PT_NUMBER(tracker.recover_max_length, 0, kMax, "m", "... longest"),
    PT_NUMBER(tracker.recover_min_height, 0, kMax, "m", "... shortest"),
    PT_NUMBER(tracker.recover_min_points, 0, kLong, "points", "... fewest points"),
    PT_OPTION(tracker.prediction,
              "Where a track is expected next (thesis ch. 6 future work): shift (last shift per "
              "scan, the paper), history (fit over the kept states) or kalman (constant-velocity "
              "Kalman filter, best measured, tools/scenarios/RESULTS.md)"),
    PT_OPTION(tracker.assignment,
              "Tracks to persons: gnn (greedy nearest first, the paper) or hungarian (optimal)"),
    PT_OPTION(tracker.gate_grows_with_missed, "Gate scales with (missed + 1), capped at 3x"),
    PT_OPTION(tracker.recover_updates_centre, "A recovered object also moves the track (damped)"),
    PT_OPTION(tracker.coast_occluded, "A missed track hidden behind something closer does not age"),
    PT_NUMBER(tracker.max_coast, 0, kLong, "scans",
              "Scans a hidden track may coast on top of max_missed"),
    PT_NUMBER(tracker.max_extrapolate_s, 0, kLong, "s",
              "Time of constant velocity a prediction adds at most; 0 = no cap"),
    PT_NUMBER(
        tracker.report_missed, -1, kLong, "scans",
        "A confirmed track missed for more scans than this is reported \"coasting\" (kept, "
        "but not seen now) instead of \"confirmed\"; -1 reports every live confirmed track as "
        "confirmed"),
    PT_OPTION(tracker.report_predicted, "A missed track is reported where it is predicted to be"),
    PT_NUMBER(tracker.kalman_accel, 0, kMax, "m/s^2",
              "Process noise of the constant-velocity Kalman filter"),
    PT_NUMBER(tracker.kalman_meas, 0, kMax, "m", "Measurement noise of a person centroid"),
    PT_NUMBER(tracker.revive_s, 0, kLong, "s",
              "Re-identification: a track confirmed within revive_radius_m of where a lost track "
              "was last seen, at most revive_s after it was deleted and within revive_height_m of "
              "its mean height, continues the lost track's id. 0 turns it off"),
    PT_NUMBER(tracker.revive_radius_m, 0, kMax, "m", "See revive_s"),
    PT_NUMBER(tracker.revive_height_m, 0, kMax, "m", "See revive_s; 0 = any height"),
    PT_NUMBER(tracker.revive_stale_s, 0, kMax, "s",
              "A confirmed track unmatched this long (hidden where the person vanished) is revived "
              "like a lost one: the new track takes its id and it goes. 0 = only deleted tracks "
              "are revived"),
    PT_NUMBER(tracker.revive_speed_mps, 0, kMax, "m/s",
              "Such a hidden track is revived farther than revive_radius_m when it was unseen long "
              "enough for a person walking at this speed to get there (behind the occluder, they "
              "walked on)"),
    PT_OPTION(tracker.match_last_seen,
              "A track missed last scan also matches persons near where it was last seen, not only "
              "near its prediction: a hidden person may have stopped or turned back"),

    PT_ROW(frame_period_s, 0, 1, kOpen, "s",
           "Seconds between scans; unset, it is taken from the sensor's lidar_mode (0.1 at 10 "
           "Hz, 0.05 at 20 Hz)"),
    PT_OPTION(report_tentative, "Also report tentative tracks (FrameResult::tentative)"),
    PT_OPTION(roi_skip_background_surface, "ROIs add points in front of the background only"),
    PT_NUMBER(roi_surface_margin, 0, kMax, "m",
              "How far a ROI point must lie in front of the background surface"),
    PT_OPTION(debug, "Fill FrameResult::debug (objects, voxels, votes, point labels)"),

    PT_OPTION(level.enabled,
              "Perceive a tilted sensor's scans in the gravity-aligned frame of its estimated "
              "pitch and roll (IMU, else the floor), so heights and floor contact hold"),
    PT_NUMBER(level.min_tilt_deg, 0, 90, "deg",
              "A smaller estimated tilt is taken as level: the scan is used as it is"),
    PT_OPTION(level.use_imu, "Tilt from the IMU's accelerometer, averaged while still"),
    PT_OPTION(level.use_floor,
              "Without IMU packets, tilt from the floor plane found in the first scan"),
    PT_NUMBER(level.imu_min_samples, 1, kLong, "samples",
              "Still accelerometer samples needed for an IMU tilt (100 Hz)"),
    PT_NUMBER(level.imu_still_dps, 0, kMax, "deg/s",
              "Gyro magnitude under which an IMU sample counts as still"),
    PT_OPTION(level.level_frame_tracks,
              "Report tracks in the level frame (z up, x the sensor's x turned onto the floor, "
              "same origin) instead of the sensor frame"),
};

#undef PT_OPTION
#undef PT_NUMBER
#undef PT_ROW
#undef PT_AT

// Shortest text that reads back as the same float (0.2f is "0.2", not "0.200000003").
std::string float_text(float v) {
    char buf[32];
    for (int digits = 1; digits <= 9; ++digits) {
        std::snprintf(buf, sizeof buf, "%.*g", digits, double(v));
        if (std::strtof(buf, nullptr) == v) break;
    }
    std::string s = buf;
    if (s.find_first_of(".e") == std::string::npos) s += ".0";  // YAML reads it as a real
    return s;
}

std::string number_text(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.15g", v);
    return buf;
}

template <typename E>
std::string names_text(const NameTable<E>& table) {
    std::string all;
    for (const auto& [v, name] : table) all += (all.empty() ? "" : ", ") + std::string(name);
    return all;
}

// Reading through the field's accessor does not change the params.
PipelineParams& readable(const PipelineParams& p) { return const_cast<PipelineParams&>(p); }

}  // namespace

const std::vector<Setting>& pipeline_settings() { return kSettings; }

std::string setting_value(const Setting& s, const PipelineParams& p) {
    return std::visit(
        [&](auto field) -> std::string {
            const auto& v = field(readable(p));
            using T = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<T, float>)
                return float_text(v);
            else if constexpr (std::is_same_v<T, int>)
                return std::to_string(v);
            else if constexpr (std::is_same_v<T, bool>)
                return v ? "true" : "false";
            else
                return to_string(names_of(T{}), v);
        },
        s.field);
}

std::string setting_range(const Setting& s) {
    return std::visit(
        [&](auto field) -> std::string {
            using T = std::decay_t<decltype(field(std::declval<PipelineParams&>()))>;
            if constexpr (std::is_same_v<T, bool>)
                return "true or false";
            else if constexpr (std::is_enum_v<T>)
                return names_text(names_of(T{}));
            else
                return number_text(s.lo) + (s.lo_open ? " < x <= " : " <= x <= ") +
                       number_text(s.hi);
        },
        s.field);
}

std::vector<std::string> differing_settings(const PipelineParams& a, const PipelineParams& b) {
    std::vector<std::string> keys;
    for (const Setting& s : kSettings) {
        const bool same =
            std::visit([&](auto f) { return f(readable(a)) == f(readable(b)); }, s.field);
        if (!same) keys.push_back(s.key);
    }
    return keys;
}

}  // namespace persontrack::perception
