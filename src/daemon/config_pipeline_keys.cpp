// pipeline.* keys: one per field of perception::PipelineParams, ranges that keep the method sane.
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
        {"pipeline.report_tentative", bool_key(PT_FIELD(report_tentative))},
        {"pipeline.voxel.radius", real_key(PT_FIELD(voxel.radius), 0.0, 5.0, true)},
        {"pipeline.voxel.min_points", int_key(PT_FIELD(voxel.min_points), 1, 10000)},
        {"pipeline.voxel.ground_normal_z", real_key(PT_FIELD(voxel.ground_normal_z), 0.0, 1.0)},
        {"pipeline.background.calibration_scans",
         int_key(PT_FIELD(background.calibration_scans), 0, 1000)},
        {"pipeline.classifier.max_height",
         real_key(PT_FIELD(classifier.max_height), 0.0, 10.0, true)},
        {"pipeline.classifier.min_height", real_key(PT_FIELD(classifier.min_height), 0.0, 10.0)},
        {"pipeline.classifier.max_width",
         real_key(PT_FIELD(classifier.max_width), 0.0, 10.0, true)},
        {"pipeline.classifier.normals_share",
         real_key(PT_FIELD(classifier.normals_share), 0.0, 1.0)},
        {"pipeline.classifier.shape_weight",
         real_key(PT_FIELD(classifier.shape_weight), 0.0, 100.0)},
        {"pipeline.classifier.normals_weight",
         real_key(PT_FIELD(classifier.normals_weight), 0.0, 100.0)},
        {"pipeline.classifier.shadow_weight",
         real_key(PT_FIELD(classifier.shadow_weight), 0.0, 100.0)},
        {"pipeline.tracker.confirm_hits", int_key(PT_FIELD(tracker.confirm_hits), 1, 1000)},
        {"pipeline.tracker.confirm_window", int_key(PT_FIELD(tracker.confirm_window), 1, 1000)},
        {"pipeline.tracker.gate_m", real_key(PT_FIELD(tracker.gate_m), 0.0, 100.0, true)},
        {"pipeline.tracker.max_missed", int_key(PT_FIELD(tracker.max_missed), 0, 100000)},
        {"pipeline.tracker.history", int_key(PT_FIELD(tracker.history), 1, 100000)},
        {"pipeline.tracker.recover_gate_m", real_key(PT_FIELD(tracker.recover_gate_m), 0.0, 100.0)},
        {"pipeline.tracker.roi_radius_m", real_key(PT_FIELD(tracker.roi_radius_m), 0.0, 100.0)},
    };
    return keys;
}

#undef PT_FIELD

}  // namespace persontrack::daemon::detail
