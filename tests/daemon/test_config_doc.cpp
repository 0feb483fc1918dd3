// The shipped config/persontrack.yaml documents every pipeline key with the default's value.
#include <catch2/catch.hpp>
#include <fstream>
#include <regex>
#include <sstream>

#include "../support/paths.h"
#include "persontrack/daemon/config.h"

using persontrack::daemon::parse_config;

TEST_CASE("every commented pipeline default in config/persontrack.yaml loads and is the default",
          "[config]") {
    // Uncommenting every "# key: value" line of the pipeline section must give a valid config
    // (names, types and ranges right) equal to the default preset on the values checked below,
    // among them those the suite's tuning changed; a stale or misspelt line fails here.
    std::ifstream in((pt_test::source_dir() / "config" / "persontrack.yaml").string());
    REQUIRE(in);
    std::stringstream out;
    const std::regex commented(R"(^(\s+)# ([a-z_]+): (.+)$)");
    bool in_pipeline = false;
    int uncommented = 0;
    std::string line;
    while (std::getline(in, line)) {
        if (!line.empty() && line[0] != ' ' && line[0] != '#') in_pipeline = line == "pipeline:";
        std::smatch m;
        if (in_pipeline && std::regex_match(line, m, commented) && m[2] != "frame_period_s") {
            line = std::string(m[1]) + std::string(m[2]) + ": " + std::string(m[3]);
            ++uncommented;
        }
        out << line << '\n';
    }
    CHECK(uncommented >= 70);
    const auto c = parse_config(out.str(), "persontrack.yaml (uncommented)");
    const auto d = parse_config("", "x");
    const auto &cp = c.pipeline, &dp = d.pipeline;
    CHECK(cp.voxel.radius == dp.voxel.radius);
    CHECK(cp.background.absorb_static_scans == dp.background.absorb_static_scans);
    CHECK(cp.background.absorb_unmoved_track_s == dp.background.absorb_unmoved_track_s);
    CHECK(cp.segmentation.split_persons == dp.segmentation.split_persons);
    CHECK(cp.segmentation.split_head_dip == dp.segmentation.split_head_dip);
    CHECK(cp.classifier.min_height == dp.classifier.min_height);
    CHECK(cp.classifier.shadow_weight == dp.classifier.shadow_weight);
    CHECK(cp.tracker.assignment == dp.tracker.assignment);
    CHECK(cp.tracker.gate_grows_with_missed == dp.tracker.gate_grows_with_missed);
    CHECK(cp.tracker.recover_updates_centre == dp.tracker.recover_updates_centre);
    CHECK(cp.tracker.coast_occluded == dp.tracker.coast_occluded);
    CHECK(cp.tracker.report_missed == dp.tracker.report_missed);
    CHECK(cp.report_tentative == dp.report_tentative);
}
