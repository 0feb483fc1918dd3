// pipeline.* keys: one per field of perception::PipelineParams (keep in step with params.h),
// ranges that keep the method sane.
#include "config_keys.h"

namespace persontrack::daemon::detail {

#define PT_FIELD(member) \
    [](DaemonConfig & c) -> auto& { return c.pipeline.member; }

std::vector<Key> pipeline_keys() {
    std::vector<Key> keys = {
        // preset is applied before every other pipeline key (see config.cpp), so only checked here.
        {"pipeline.preset",
         [](DaemonConfig& c, const YAML::Node& n, const Place& p) {
             const std::string name = read_string(n, p);
             if (name != "default" && name != "paper")
                 p.fail("unknown preset '" + name + "' (expected default or paper)");
             c.pipeline.preset = name;
         }},
        {"pipeline.frame_period_s",
         [](DaemonConfig& c, const YAML::Node& n, const Place& p) {
             c.pipeline.frame_period_s = static_cast<float>(read_double(n, p, 0.0, 1.0, true));
             c.frame_period_set = true;
         }},
        {"pipeline.voxel.radius", real_key(PT_FIELD(voxel.radius), 0.0, 5.0, true)},
        {"pipeline.voxel.min_points", int_key(PT_FIELD(voxel.min_points), 0, 1000000)},
        {"pipeline.voxel.min_range", real_key(PT_FIELD(voxel.min_range), 0.0, 1000.0)},
        {"pipeline.voxel.ground_normal_z", real_key(PT_FIELD(voxel.ground_normal_z), 0.0, 1.0)},
        {"pipeline.voxel.ground_max_height",
         real_key(PT_FIELD(voxel.ground_max_height), 0.0, 1000.0)},
        {"pipeline.voxel.floor_band", real_key(PT_FIELD(voxel.floor_band), 0.0, 1000.0)},
        {"pipeline.background.calibration_scans",
         int_key(PT_FIELD(background.calibration_scans), 0, 1000000)},
        {"pipeline.background.radius_factor",
         real_key(PT_FIELD(background.radius_factor), 0.0, 1000.0)},
        {"pipeline.background.retire_see_through",
         bool_key(PT_FIELD(background.retire_see_through))},
        {"pipeline.background.see_through_margin",
         real_key(PT_FIELD(background.see_through_margin), 0.0, 1000.0)},
        {"pipeline.background.see_through_share",
         real_key(PT_FIELD(background.see_through_share), 0.0, 1.0)},
        {"pipeline.background.retire_scans",
         int_key(PT_FIELD(background.retire_scans), 0, 1000000)},
        {"pipeline.background.absorb_static_scans",
         int_key(PT_FIELD(background.absorb_static_scans), 0, 1000000)},
        {"pipeline.background.absorb_tolerance",
         real_key(PT_FIELD(background.absorb_tolerance), 0.0, 1000.0)},
        {"pipeline.segmentation.link_margin",
         real_key(PT_FIELD(segmentation.link_margin), 0.0, 1000.0)},
        {"pipeline.segmentation.link_gap_beams",
         real_key(PT_FIELD(segmentation.link_gap_beams), 0.0, 1000.0)},
        {"pipeline.segmentation.link_max_gap",
         real_key(PT_FIELD(segmentation.link_max_gap), 0.0, 1000.0)},
        {"pipeline.segmentation.intensity_min_sigma",
         real_key(PT_FIELD(segmentation.intensity_min_sigma), 0.0, 1000.0)},
        {"pipeline.segmentation.reflectivity_min_sigma",
         real_key(PT_FIELD(segmentation.reflectivity_min_sigma), 0.0, 1000.0)},
        {"pipeline.segmentation.use_intensity", bool_key(PT_FIELD(segmentation.use_intensity))},
        {"pipeline.segmentation.use_reflectivity",
         bool_key(PT_FIELD(segmentation.use_reflectivity))},
        {"pipeline.classifier.max_height", real_key(PT_FIELD(classifier.max_height), 0.0, 1000.0)},
        {"pipeline.classifier.min_height", real_key(PT_FIELD(classifier.min_height), 0.0, 1000.0)},
        {"pipeline.classifier.min_height_clipped",
         real_key(PT_FIELD(classifier.min_height_clipped), 0.0, 1000.0)},
        {"pipeline.classifier.max_width", real_key(PT_FIELD(classifier.max_width), 0.0, 1000.0)},
        {"pipeline.classifier.max_length", real_key(PT_FIELD(classifier.max_length), 0.0, 1000.0)},
        {"pipeline.classifier.max_aspect", real_key(PT_FIELD(classifier.max_aspect), 0.0, 1000.0)},
        {"pipeline.classifier.min_points", int_key(PT_FIELD(classifier.min_points), 0, 1000000)},
        {"pipeline.classifier.max_floor_gap",
         real_key(PT_FIELD(classifier.max_floor_gap), 0.0, 1000.0)},
        {"pipeline.classifier.normals_share",
         real_key(PT_FIELD(classifier.normals_share), 0.0, 1.0)},
        {"pipeline.classifier.normals_rotation_invariant",
         bool_key(PT_FIELD(classifier.normals_rotation_invariant))},
        {"pipeline.classifier.wall_plane_rms",
         real_key(PT_FIELD(classifier.wall_plane_rms), 0.0, 1000.0)},
        {"pipeline.classifier.wall_flatness",
         real_key(PT_FIELD(classifier.wall_flatness), 0.0, 1000.0)},
        {"pipeline.classifier.shadow", bool_key(PT_FIELD(classifier.shadow))},
        {"pipeline.classifier.shadow_overlap",
         real_key(PT_FIELD(classifier.shadow_overlap), 0.0, 1000.0)},
        {"pipeline.classifier.shadow_margin_deg",
         real_key(PT_FIELD(classifier.shadow_margin_deg), 0.0, 1000.0)},
        {"pipeline.classifier.shape_weight",
         real_key(PT_FIELD(classifier.shape_weight), 0.0, 1000.0)},
        {"pipeline.classifier.normals_weight",
         real_key(PT_FIELD(classifier.normals_weight), 0.0, 1000.0)},
        {"pipeline.classifier.shadow_weight",
         real_key(PT_FIELD(classifier.shadow_weight), 0.0, 1000.0)},
        {"pipeline.tracker.confirm_hits", int_key(PT_FIELD(tracker.confirm_hits), 1, 1000000)},
        {"pipeline.tracker.confirm_window", int_key(PT_FIELD(tracker.confirm_window), 1, 1000000)},
        {"pipeline.tracker.gate_m", real_key(PT_FIELD(tracker.gate_m), 0.0, 100.0, true)},
        {"pipeline.tracker.max_missed", int_key(PT_FIELD(tracker.max_missed), 0, 1000000)},
        {"pipeline.tracker.history", int_key(PT_FIELD(tracker.history), 1, 1000000)},
        {"pipeline.tracker.recover_gate_m",
         real_key(PT_FIELD(tracker.recover_gate_m), 0.0, 1000.0)},
        {"pipeline.tracker.roi_radius_m", real_key(PT_FIELD(tracker.roi_radius_m), 0.0, 1000.0)},
        {"pipeline.tracker.recover_max_height",
         real_key(PT_FIELD(tracker.recover_max_height), 0.0, 1000.0)},
        {"pipeline.tracker.recover_max_width",
         real_key(PT_FIELD(tracker.recover_max_width), 0.0, 1000.0)},
        {"pipeline.tracker.recover_max_length",
         real_key(PT_FIELD(tracker.recover_max_length), 0.0, 1000.0)},
        {"pipeline.tracker.recover_min_height",
         real_key(PT_FIELD(tracker.recover_min_height), 0.0, 1000.0)},
        {"pipeline.tracker.recover_min_points",
         int_key(PT_FIELD(tracker.recover_min_points), 0, 1000000)},
        {"pipeline.tracker.prediction",
         choice_key(PT_FIELD(tracker.prediction), {"shift", "history", "kalman"})},
        {"pipeline.tracker.assignment",
         choice_key(PT_FIELD(tracker.assignment), {"gnn", "hungarian"})},
        {"pipeline.tracker.gate_grows_with_missed",
         bool_key(PT_FIELD(tracker.gate_grows_with_missed))},
        {"pipeline.tracker.recover_updates_centre",
         bool_key(PT_FIELD(tracker.recover_updates_centre))},
        {"pipeline.tracker.coast_occluded", bool_key(PT_FIELD(tracker.coast_occluded))},
        {"pipeline.tracker.max_coast", int_key(PT_FIELD(tracker.max_coast), 0, 1000000)},
        {"pipeline.tracker.kalman_accel", real_key(PT_FIELD(tracker.kalman_accel), 0.0, 1000.0)},
        {"pipeline.tracker.kalman_meas", real_key(PT_FIELD(tracker.kalman_meas), 0.0, 1000.0)},
        {"pipeline.report_tentative", bool_key(PT_FIELD(report_tentative))},
        {"pipeline.roi_skip_background_surface", bool_key(PT_FIELD(roi_skip_background_surface))},
        {"pipeline.roi_surface_margin", real_key(PT_FIELD(roi_surface_margin), 0.0, 1000.0)},
        {"pipeline.debug", bool_key(PT_FIELD(debug))},
    };
    return keys;
}

#undef PT_FIELD

}  // namespace persontrack::daemon::detail
