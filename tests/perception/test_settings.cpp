// The settings table: each row reaches its own field, values print as the config reads them,
// and the presets differ where params.cpp says.
#include <catch2/catch.hpp>
#include <set>
#include <string>

#include "persontrack/perception/params.h"
#include "persontrack/perception/settings.h"

using namespace persontrack::perception;

TEST_CASE("every setting row names its own field once", "[perception][settings]") {
    // Changing one field through a row changes that setting and no other: no two rows share a
    // field, and no key is listed twice.
    std::set<std::string> keys;
    const PipelineParams base = preset_params("default");
    for (const Setting& s : pipeline_settings()) {
        INFO(s.key);
        CHECK(keys.insert(s.key).second);
        PipelineParams changed = base;
        std::visit(
            [&](auto field) {
                auto& v = field(changed);
                using T = std::decay_t<decltype(v)>;
                if constexpr (std::is_same_v<T, bool>)
                    v = !v;
                else if constexpr (std::is_enum_v<T>)
                    v = v == names_of(T{}).front().first ? names_of(T{}).back().first
                                                         : names_of(T{}).front().first;
                else
                    v = v + T(1);
            },
            s.field);
        CHECK(differing_settings(changed, base) == std::vector<std::string>{s.key});
    }
    CHECK(keys.size() >= 80);
}

TEST_CASE("setting values print as the config writes them", "[perception][settings]") {
    const PipelineParams p = preset_params("default");
    auto value = [&](const std::string& key) {
        for (const Setting& s : pipeline_settings())
            if (key == s.key) return setting_value(s, p);
        return std::string("missing");
    };
    CHECK(value("voxel.radius") == "0.2");  // shortest text that reads back as the float
    CHECK(value("background.radius_factor") == "2.0");  // still a real to YAML readers
    CHECK(value("voxel.min_points") == "3");
    CHECK(value("tracker.prediction") == "kalman");
    CHECK(value("tracker.report_missed") == "2");
    CHECK(value("debug") == "false");
    CHECK(value("classifier.wall_flatness") == "0.012");
}

TEST_CASE("the paper preset differs from the default where params.cpp sets it",
          "[perception][settings]") {
    // The method as written switches off every measured improvement, and nothing else.
    const auto d = differing_settings(preset_params("paper"), preset_params("default"));
    const std::vector<std::string> expected = {"mixed_pixels.enabled",
                                               "background.retire_see_through",
                                               "background.absorb_static_scans",
                                               "background.absorb_unmoved_track_s",
                                               "background.absorb_startup_unmoved_s",
                                               "background.hold_unmoved_new_tracks",
                                               "background.floor_cover_m",
                                               "segmentation.split_persons",
                                               "segmentation.split_furniture",
                                               "classifier.min_height",
                                               "classifier.max_floor_gap",
                                               "classifier.normals_rotation_invariant",
                                               "classifier.shadow_weight",
                                               "tracker.prediction",
                                               "tracker.assignment",
                                               "tracker.gate_grows_with_missed",
                                               "tracker.recover_updates_centre",
                                               "tracker.coast_occluded",
                                               "tracker.max_extrapolate_s",
                                               "tracker.report_missed",
                                               "tracker.report_predicted",
                                               "tracker.revive_s",
                                               "tracker.match_last_seen",
                                               "roi_skip_background_surface"};
    CHECK(d == expected);
}

TEST_CASE("option names map to their enums and back", "[perception][settings]") {
    for (const auto& [v, name] : prediction_names()) {
        CHECK(from_string(prediction_names(), name) == v);
        CHECK(std::string(to_string(v)) == name);
    }
    for (const auto& [v, name] : assignment_names())
        CHECK(from_string(assignment_names(), name) == v);
    CHECK_FALSE(from_string(prediction_names(), "Kalman").has_value());  // names are exact
}
