// The pipeline on the simulator's own scenario files (issue 4 "Must show"): the standing person
// of standing-start never enters the background model, and the empty office never yields a
// person that persists.
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "persontrack/ouster/destagger.h"
#include "persontrack/perception/point_lut.h"
#include "persontrack/perception/pipeline.h"
#include "persontrack/sim/simulator.h"
#include "support/paths.h"

using namespace persontrack;

namespace {

std::string scenario_file(const std::string& name) {
    return (pt_test::source_dir() / "tools" / "scenarios" / (name + ".yaml")).string();
}

perception::PipelineParams at_period(perception::PipelineParams p, double period_s) {
    p.frame_period_s = float(period_s);
    return p;
}

// Drives frames [0, frames) of a scenario through make_scan_points + Pipeline, as replay does.
struct SimRun {
    sim::Simulator sim;
    perception::PointLut lut;
    perception::Pipeline pipe;
    sim::SimFrame frame;
    perception::ScanPoints points;

    SimRun(const std::string& name, perception::PipelineParams params)
        : sim(sim::load_scenario(scenario_file(name)), 1),
          lut(perception::make_point_lut(sim.info())),
          pipe(at_period(params, sim.frame_period_s())) {}

    perception::FrameResult step(int index) {
        sim.frame(index, frame);
        perception::make_scan_points(frame.scan, lut, points);
        return pipe.process(points);
    }
};

}  // namespace

TEST_CASE("standing-start: the person standing during calibration is not in the background",
          "[perception][sim]") {
    // The person stands still from frame 0 through model creation, the 4 calibration scans and
    // until 5 s. On every frame once the model is ready, not one pixel the simulator says hit the
    // person's body is labelled background: neither the person's voxels nor the floor around its
    // feet (whose 2r neighbourhood would swallow the lower legs) entered the model, and the
    // static-point absorption did not add them later. The person is tracked within 1 s.
    auto params = perception::preset_params("default");
    params.debug = true;
    SimRun run("standing-start", params);
    const auto& info = run.sim.info();
    int first_tracked = -1, ready_frames = 0, on_person = 0, background = 0;
    for (int i = 0; i < 50; ++i) {  // the script's wait_until: 5.0
        const perception::FrameResult r = run.step(i);
        if (first_tracked < 0 && !r.tracks.empty()) first_tracked = i;
        if (!r.background_ready) continue;
        ++ready_frames;
        REQUIRE(run.frame.truth.persons.size() == 1);
        const auto& truth = run.frame.truth.persons[0];
        REQUIRE(truth.visible);
        // owner is staggered like the scan; point labels are per destaggered pixel.
        const auto owner = ouster::destaggered(run.frame.owner, run.frame.scan.h, run.frame.scan.w,
                                               info.pixel_shift_by_row);
        REQUIRE(r.debug.point_labels.size() == owner.size());
        for (size_t p = 0; p < owner.size(); ++p) {
            if (owner[p] != uint32_t(truth.id) || run.points.range_m[p] <= 0) continue;
            ++on_person;
            background += r.debug.point_labels[p] == perception::PointLabel::Background;
        }
    }
    CHECK(ready_frames >= 44);
    CHECK(on_person >= 44 * 200);
    CHECK(background == 0);
    CHECK(first_tracked >= 0);
    CHECK(first_tracked <= 10);
}

TEST_CASE("empty: no person-classified object persists for 3 frames after calibration",
          "[perception][sim]") {
    // Only furniture, noise and a swinging door: a person persisting 3 frames would confirm a
    // track, so after calibration there must never be a confirmed track.
    SimRun run("empty", perception::preset_params("default"));
    int ready_frames = 0, frames_with_tracks = 0;
    for (int i = 0; i < 120; ++i) {
        const auto r = run.step(i);
        if (!r.background_ready) continue;
        ++ready_frames;
        frames_with_tracks += !r.tracks.empty();
    }
    CHECK(ready_frames >= 110);
    CHECK(frames_with_tracks == 0);
}
