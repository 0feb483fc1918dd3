// Issue 14 part 2 on simulated scenes (tests/scenarios): person-sized things present at start-up
// are not persons for good while a person standing from start-up is tracked; persons cut by a
// narrow field of view (OS2-128) are found from the band of the view they fill.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "persontrack/perception/classifier.h"
#include "persontrack/perception/pipeline.h"
#include "persontrack/perception/point_lut.h"
#include "persontrack/sim/random_scenario.h"
#include "persontrack/sim/sensor_motion.h"
#include "persontrack/sim/simulator.h"
#include "support/paths.h"

using namespace persontrack;

namespace {

// Frames through make_scan_points + Pipeline with the mount's still accelerometer readings
// (10 per scan), as replay feeds them; scored as the scorer does (0.5 m, confirmed tracks).
struct SceneRun {
    sim::Simulator sim;
    perception::PointLut lut;
    perception::Pipeline pipe;
    sim::SimFrame frame;
    perception::ScanPoints points;
    perception::FrameResult result;

    SceneRun(const std::string& name, perception::PipelineParams p)
        : SceneRun(sim::load_scenario(
                       (pt_test::source_dir() / "tests" / "scenarios" / (name + ".yaml")).string()),
                   p) {}
    SceneRun(sim::Scenario scenario, perception::PipelineParams p)
        : sim(std::move(scenario), 1),
          lut(perception::make_point_lut(sim.info())),
          pipe((p.frame_period_s = float(sim.frame_period_s()), p)) {}

    void step(int index) {
        const sim::V3 a = sim::sensor_accel_g(sim.scenario().sensor, 0.0);
        for (int k = 0; k < 10; ++k) {
            perception::ImuReading r;
            r.time_ns = uint64_t(index * 10 + k) * 10000000;
            r.accel_g[0] = float(a.x());
            r.accel_g[1] = float(a.y());
            r.accel_g[2] = float(a.z());
            pipe.add_imu(r);
        }
        sim.frame(index, frame);
        perception::make_scan_points(frame.scan, lut, points);
        result = pipe.process(points);
    }

    static bool confirmed(const perception::TrackOutput& o) {
        return o.state == perception::TrackState::Confirmed;
    }

    // Visible truth persons (within max_range m; only `id` when given) this frame, and how many
    // of them a confirmed track matches.
    void recall(int& visible, int& matched, double max_range = 1e9, int id = 0) const {
        for (const sim::ObjectTruth& t : frame.truth.persons) {
            if (!t.visible || std::hypot(t.x, t.y) > max_range || (id && t.id != id)) continue;
            ++visible;
            for (const perception::TrackOutput& o : result.tracks)
                if (confirmed(o) && std::hypot(o.x - t.x, o.y - t.y) <= 0.5) {
                    ++matched;
                    break;
                }
        }
    }

    // Confirmed tracks farther than 0.8 m from every truth person: claims of a person where none
    // is.
    int false_tracks() const {
        int n = 0;
        for (const perception::TrackOutput& o : result.tracks) {
            if (!confirmed(o)) continue;
            bool person = false;
            for (const sim::ObjectTruth& t : frame.truth.persons)
                person = person || std::hypot(o.x - t.x, o.y - t.y) <= 0.8;
            n += !person;
        }
        return n;
    }
};

}  // namespace

TEST_CASE("person-sized things present at start-up stop being persons, a standing person stays",
          "[perception][generalisation][sim]") {
    // tests/scenarios/startup-still-things.yaml: a coat stand, a plant and a sign are there
    // from the first scan, as is a person standing still for 8 s before walking. Without
    // background.absorb_startup_unmoved_s the things are confirmed persons to the end; with it
    // they are gone after it (10 s), while the person is tracked standing and walking.
    auto run_scene = [](float startup_s, int& early_false, int& late_false, double& recall) {
        auto p = perception::preset_params("default");
        p.background.absorb_startup_unmoved_s = startup_s;
        SceneRun run("startup-still-things", p);
        int visible = 0, matched = 0;
        early_false = late_false = 0;
        for (int i = 0; i < 350; ++i) {
            run.step(i);
            if (i >= 10) run.recall(visible, matched);
            if (i >= 10 && i < 150) early_false += run.false_tracks();
            if (i >= 250) late_false += run.false_tracks();
        }
        recall = visible ? double(matched) / visible : 0.0;
        INFO("visible " << visible);
        CHECK(visible >= 300);
    };
    int early = 0, late = 0;
    double recall = 0;
    run_scene(0.f, early, late, recall);  // the rule off: what the test guards against
    CHECK(late > 0);
    run_scene(perception::BackgroundParams{}.absorb_startup_unmoved_s, early, late, recall);
    CHECK(perception::BackgroundParams{}.absorb_startup_unmoved_s <= 10.f);
    CHECK(late == 0);
    CHECK(recall >= 0.9);
}

TEST_CASE("narrow view: persons cut to their upper body by the view of an OS2-128 are tracked",
          "[perception][generalisation][sim]") {
    // tests/scenarios/narrow-fov-corridor.yaml: within 10 m an OS2-128 2 m high sees a person
    // only above its lowest beam (-11 degrees): the head alone at 2.5 m. The clipped-height rule
    // takes the band the view shows at the person's range, not a fixed 0.5 m.
    auto p = perception::preset_params("default");
    SceneRun run("narrow-fov-corridor", p);
    int visible = 0, matched = 0, near_visible = 0, near_matched = 0, false_tracks = 0;
    for (int i = 0; i < 200; ++i) {
        run.step(i);
        if (i < 10) continue;
        run.recall(visible, matched);
        run.recall(near_visible, near_matched, 8.0);
        false_tracks += run.false_tracks();
    }
    WARN("narrow view: recall " << matched << "/" << visible << ", within 8 m " << near_matched
                                << "/" << near_visible << ", false track-frames " << false_tracks);
    // main before the floor fix (b50a078): 94.8 % over the scene (persontrack eval).
    CHECK(near_visible >= 100);
    CHECK(double(near_matched) / near_visible >= 0.95);
    CHECK(double(matched) / visible >= 0.96);
    CHECK(false_tracks <= 10);
}

TEST_CASE("persons seen from a tilted sensor keep the legs a floor voxel's sphere took",
          "[perception][generalisation][sim]") {
    // Generated scene `persontrack sim --random 2` (tuning half): an OS0-32 2.48 m high in a
    // hall, pitched 14 degrees (levelled). A floor voxel's 0.4 m background sphere makes the
    // lower 0.4 m of a person static: person 4, walking 5-9 m away after 20 s, is then never a
    // person (0 of its 69 visible frames with background.floor_cover_m 0, the sphere). The
    // floor slab holding only the voxel's own points keeps the legs moving.
    auto run_scene = [](float floor_cover_m) {
        auto p = perception::preset_params("default");
        p.background.floor_cover_m = floor_cover_m;
        SceneRun run(sim::random_scenario(2), p);
        REQUIRE(run.sim.frame_period_s() == Approx(0.05));
        int visible = 0, matched = 0;
        for (int i = 0; i < 560; ++i) {
            run.step(i);
            if (i >= 400) run.recall(visible, matched, 1e9, 4);
        }
        INFO("floor_cover_m " << floor_cover_m << ": " << matched << " of " << visible);
        CHECK(visible >= 60);
        return visible ? double(matched) / visible : 0.0;
    };
    CHECK(run_scene(0.f) < 0.1);  // the sphere: what the slab fixes
    CHECK(run_scene(perception::BackgroundParams{}.floor_cover_m) >= 0.35);
}

TEST_CASE("the clipped-height rule asks for the band the view shows at the object's range",
          "[perception][generalisation]") {
    // An OS2-128's beams span +-11.1 degrees; the sensor is 2 m above the floor. At 2.6 m a
    // 1.0 m person is wholly below the lowest beam, so a cut-off object need only show
    // min_height_visible; at 12 m the whole lower metre is in view: min_height_clipped again;
    // with no floor known the rule stays the fixed one.
    perception::ClassifierParams p;
    perception::GroundContext g;
    g.floor_z = -2.0f;
    g.lowest_elevation = -0.194f;
    g.highest_elevation = 0.194f;
    perception::Object o;
    o.centroid = Eigen::Vector3f(2.6f, 0.f, -0.4f);
    CHECK(perception::clipped_min_height(o, p, g) == Approx(p.min_height_visible));
    o.centroid = Eigen::Vector3f(0.f, 12.f, -1.2f);
    CHECK(perception::clipped_min_height(o, p, g) == Approx(p.min_height_clipped));
    o.centroid = Eigen::Vector3f(7.f, 0.f, -1.f);  // from 0.63 m above the floor: 0.37 m of it
    CHECK(perception::clipped_min_height(o, p, g) ==
          Approx(1.0f - (2.0f - 7.f * std::tan(0.194f))).margin(0.01));
    g.floor_z = std::numeric_limits<float>::quiet_NaN();
    o.centroid = Eigen::Vector3f(2.6f, 0.f, -0.4f);
    CHECK(perception::clipped_min_height(o, p, g) == Approx(p.min_height_clipped));
}

TEST_CASE("narrow view: the floor seen only far away in grazing lines is the floor",
          "[perception][generalisation][sim]") {
    // sim --random 10: an OS-2-128 1.996 m high on a corridor's end wall, tilted 2.6 degrees
    // (levelled). Its lowest beam meets the floor beyond 10 m, a carpet returning 41 points in 31
    // voxels there, while its rings on the near walls and on bodies hold hundreds: counted by
    // points the floor came out at -0.67 m, 1.3 m too high (every walker's legs ground). Counted
    // by surface patches the far floor is the larger level. The other tuning scenes (all but 4,
    // whose floor is out of view: the lowest beam meets it beyond the room) keep their floor.
    for (int seed = 1; seed <= 12; ++seed) {
        if (seed == 4) continue;
        sim::Scenario scenario = sim::random_scenario(uint64_t(seed));
        const double truth = -scenario.sensor.height;
        SceneRun run(std::move(scenario), perception::preset_params("default"));
        run.step(0);
        INFO("seed " << seed << ": floor " << run.pipe.floor_z() << " m, truth " << truth);
        CHECK(std::fabs(run.pipe.floor_z() - truth) < 0.05);
    }
}
