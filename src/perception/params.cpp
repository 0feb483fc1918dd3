// The two presets: the method as written, and the best-measured configuration.
#include "persontrack/perception/params.h"

#include <stdexcept>

namespace persontrack::perception {

const NameTable<Prediction>& prediction_names() {
    static const NameTable<Prediction> names{{Prediction::Shift, "shift"},
                                             {Prediction::History, "history"},
                                             {Prediction::Kalman, "kalman"}};
    return names;
}

const NameTable<Assignment>& assignment_names() {
    static const NameTable<Assignment> names{{Assignment::Gnn, "gnn"},
                                             {Assignment::Hungarian, "hungarian"}};
    return names;
}

PipelineParams preset_params(const std::string& name) {
    PipelineParams p;  // the struct defaults are the "default" preset
    p.preset = name;
    if (name == "default") return p;
    if (name != "paper")
        throw std::invalid_argument("unknown pipeline preset '" + name +
                                    "' (expected default or paper)");
    // As written in the thesis: sensor-axis normal shares, ROIs take every point, no retirement,
    // last-shift prediction, greedy GNN, fixed gate, recovery leaves the centre alone.
    p.mixed_pixels.enabled = false;
    p.background.retire_see_through = false;
    p.background.absorb_static_scans = 0;
    p.background.absorb_unmoved_track_s = 0;
    p.background.absorb_startup_unmoved_s = 0;
    p.background.hold_unmoved_new_tracks = false;
    p.background.floor_cover_m = 0;  // Alg. 2: every background voxel covers its sphere
    p.classifier.normals_rotation_invariant = false;
    p.classifier.min_height = 0.5f;
    p.classifier.max_floor_gap = 0.f;
    p.roi_skip_background_surface = false;
    p.tracker.prediction = Prediction::Shift;
    p.tracker.assignment = Assignment::Gnn;
    p.tracker.gate_grows_with_missed = false;
    p.tracker.recover_updates_centre = false;
    p.tracker.coast_occluded = false;
    p.classifier.shadow_weight = 1.0f;
    p.segmentation.split_persons = false;
    p.segmentation.split_furniture = false;
    p.tracker.report_missed = -1;
    p.tracker.max_extrapolate_s = 0;
    p.tracker.report_predicted = false;
    p.tracker.revive_s = 0;
    p.tracker.match_last_seen = false;
    return p;
}

}  // namespace persontrack::perception
