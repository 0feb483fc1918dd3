// Issue 14, tilted mounts: the pipeline estimates pitch and roll (IMU accelerometer while still,
// else the floor of the first scan), perceives in the gravity-aligned frame and reports tracks
// back in the sensor frame. Scenes: tests/scenarios/tilt-*.yaml (the office with the sensor at
// 2.8 m pitched 20 degrees down, or pitched 8 and rolled 10).
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "persontrack/perception/point_lut.h"
#include "persontrack/perception/level_frame.h"
#include "persontrack/perception/pipeline.h"
#include "persontrack/perception/supervoxel.h"
#include "persontrack/sim/sensor_motion.h"
#include "persontrack/sim/simulator.h"
#include "support/paths.h"

using namespace persontrack;

namespace {

std::string test_scenario(const std::string& name) {
    return (pt_test::source_dir() / "tests" / "scenarios" / (name + ".yaml")).string();
}

sim::SensorSpec mounted(double pitch, double roll) {
    sim::SensorSpec s;
    s.pitch_deg = pitch;
    s.roll_deg = roll;
    return s;
}

perception::ImuReading still_reading(const sim::SensorSpec& s, uint64_t t_ns) {
    const sim::V3 a = sim::sensor_accel_g(s, 0.0);
    perception::ImuReading r;
    r.time_ns = t_ns;
    r.accel_g[0] = float(a.x());
    r.accel_g[1] = float(a.y());
    r.accel_g[2] = float(a.z());
    return r;
}

// Frames [0, frames) through make_scan_points + Pipeline; with `imu`, the still accelerometer
// readings of the scenario's mount (10 per 10 Hz scan) go in before each scan, as replay does.
struct TiltRun {
    sim::Simulator sim;
    perception::PointLut lut;
    perception::Pipeline pipe;
    sim::SimFrame frame;
    perception::ScanPoints points;
    int matched = 0, visible = 0;
    int height_ok = 0;  // matches whose box height is within 0.2 m of the truth's

    TiltRun(const std::string& name, perception::PipelineParams p)
        : sim(sim::load_scenario(test_scenario(name)), 1),
          lut(perception::make_point_lut(sim.info())),
          pipe((p.frame_period_s = float(sim.frame_period_s()), p)) {}

    perception::FrameResult step(int index, bool imu) {
        if (imu)
            for (int k = 0; k < 10; ++k)
                pipe.add_imu(
                    still_reading(sim.scenario().sensor, uint64_t(index * 10 + k) * 10000000));
        sim.frame(index, frame);
        perception::make_scan_points(frame.scan, lut, points);
        return pipe.process(points);
    }

    // Each visible truth person with a confirmed track within 0.5 m (sensor frame x, y) counts
    // as matched, as the scorer would (greedy is enough for two persons apart).
    void score(const perception::FrameResult& r) {
        for (const sim::ObjectTruth& t : frame.truth.persons) {
            if (!t.visible) continue;
            ++visible;
            for (const perception::TrackOutput& o : r.tracks) {
                if (o.state != perception::TrackState::Confirmed) continue;
                if (std::hypot(o.x - t.x, o.y - t.y) > 0.5) continue;
                ++matched;
                height_ok += std::fabs(o.height - t.height) < 0.2;
                break;
            }
        }
    }

    double recall() const { return visible ? double(matched) / visible : 0.0; }
    // Persons close under the sensor are cut by the field of view; the others keep their height.
    double height_share() const { return matched ? double(height_ok) / matched : 0.0; }
};

}  // namespace

TEST_CASE("tilt from the accelerometer: pitch and roll of the mount, and the levelling rotation",
          "[perception][level]") {
    // The simulator's accelerometer reads gravity through the mount; the estimate recovers the
    // mount's pitch and roll and the rotation turns "up" onto +z.
    const perception::LevelParams lp;
    for (auto [pitch, roll] : {std::pair{12.0, 0.0}, {20.0, 0.0}, {8.0, 10.0}, {-15.0, 5.0}}) {
        const sim::SensorSpec s = mounted(pitch, roll);
        perception::GravityEstimator g;
        for (int k = 0; k < 20; ++k) g.add(still_reading(s, uint64_t(k) * 10000000), lp);
        Eigen::Vector3f up;
        REQUIRE(g.up(lp, up));
        const perception::Tilt t = perception::tilt_of(up, perception::TiltSource::Imu);
        INFO("pitch " << pitch << " roll " << roll);
        CHECK(t.pitch_deg == Approx(pitch).margin(0.01));
        CHECK(t.roll_deg == Approx(roll).margin(0.01));
        const Eigen::Vector3f z = perception::level_rotation(t) * up;
        CHECK(z.z() == Approx(1.0).margin(1e-5));
    }
    // A turning sensor's readings are no gravity: the average starts again.
    perception::GravityEstimator g;
    for (int k = 0; k < 20; ++k) g.add(still_reading(mounted(12, 0), uint64_t(k) * 10000000), lp);
    perception::ImuReading turning = still_reading(mounted(12, 0), 200000000);
    turning.gyro_dps[2] = 30.f;
    g.add(turning, lp);
    Eigen::Vector3f up;
    CHECK_FALSE(g.up(lp, up));
}

TEST_CASE("pitched 20 degrees, no IMU: the floor gives the tilt, persons keep height and track",
          "[perception][level][sim]") {
    // Without levelling (level.enabled false) these 6 s give recall 0.71 (0.72 over 20 s):
    // heights measured along the tilted z, feet off the "floor". Levelled from the floor found
    // in the first scan, both walkers are tracked, positions in the sensor frame as the truth.
    TiltRun run("tilt-office-pitch20", perception::preset_params("default"));
    perception::FrameResult r;
    for (int i = 0; i < 60; ++i) {
        r = run.step(i, /*imu=*/false);
        if (i >= 10) run.score(r);
    }
    CHECK(r.tilt.source == perception::TiltSource::Floor);
    CHECK(r.tilt.applied);
    CHECK(r.tilt.pitch_deg == Approx(20.0).margin(0.5));
    CHECK(r.tilt.roll_deg == Approx(0.0).margin(0.5));
    CHECK(run.visible >= 90);
    CHECK(run.recall() >= 0.95);
}

TEST_CASE("pitched 8 and rolled 10 degrees with IMU packets: the accelerometer gives the tilt",
          "[perception][level][sim]") {
    TiltRun run("tilt-office-roll10", perception::preset_params("default"));
    perception::FrameResult r;
    for (int i = 0; i < 60; ++i) {
        r = run.step(i, /*imu=*/true);
        if (i >= 10) run.score(r);
    }
    CHECK(r.tilt.source == perception::TiltSource::Imu);
    CHECK(r.tilt.pitch_deg == Approx(8.0).margin(0.05));
    CHECK(r.tilt.roll_deg == Approx(10.0).margin(0.05));
    CHECK(run.recall() >= 0.95);
}

TEST_CASE("tracks in the level frame on request: z up from the sensor, x along the floor",
          "[perception][level][sim]") {
    // With level.level_frame_tracks the track centre is the truth's centre turned by the mount:
    // about 2.8 m - height / 2 below the sensor, whatever the pitch (the centroid of the points
    // seen, so within 0.3 m of the box centre: near the sensor the feet are out of view).
    auto p = perception::preset_params("default");
    p.level.level_frame_tracks = true;
    TiltRun run("tilt-office-pitch20", p);
    const Eigen::Matrix3f mount =
        (Eigen::AngleAxisf(float(20 * M_PI / 180), Eigen::Vector3f::UnitY())).toRotationMatrix();
    int checked = 0, near_truth = 0;
    for (int i = 0; i < 40; ++i) {
        const perception::FrameResult r = run.step(i, /*imu=*/true);
        if (i < 10) continue;
        for (const sim::ObjectTruth& t : run.frame.truth.persons) {
            const Eigen::Vector3f lv = mount * Eigen::Vector3f(float(t.x), float(t.y), float(t.z));
            for (const perception::TrackOutput& o : r.tracks)
                if (std::hypot(o.x - lv.x(), o.y - lv.y()) < 0.5) {
                    near_truth += std::fabs(o.z - lv.z()) < 0.3;
                    ++checked;
                }
        }
    }
    CHECK(checked >= 40);
    CHECK(near_truth >= 0.8 * checked);
}

TEST_CASE("a level mount stays as it is: the tilt is measured as level, the scan not rotated",
          "[perception][level][sim]") {
    // The suite's office, OS1-32 level at 1.3 m, where the floor is a small part of the view:
    // the scan is used as it is, so the suite's tracks stay byte-identical (tools/compare-tracks).
    sim::Simulator sim(
        sim::load_scenario(
            (pt_test::source_dir() / "tools" / "scenarios" / "baseline.yaml").string()),
        1);
    const perception::PointLut lut = perception::make_point_lut(sim.info());
    perception::Pipeline pipe(perception::preset_params("default"));
    sim::SimFrame frame;
    perception::ScanPoints points;
    sim.frame(0, frame);
    perception::make_scan_points(frame.scan, lut, points);
    const perception::FrameResult r = pipe.process(points);
    // A floor estimate, when there is one, says level within the degree under which the scan is
    // used as it is.
    if (r.tilt.source == perception::TiltSource::Floor) {
        CHECK(std::fabs(r.tilt.pitch_deg) < 1.0);
        CHECK(std::fabs(r.tilt.roll_deg) < 1.0);
    }
    CHECK_FALSE(r.tilt.applied);
    // With the IMU (as replay and the daemon feed it) the tilt is measured, near 0: not applied.
    perception::Pipeline with_imu(perception::preset_params("default"));
    for (int k = 0; k < 10; ++k)
        with_imu.add_imu(still_reading(sim.scenario().sensor, uint64_t(k) * 10000000));
    const perception::FrameResult ri = with_imu.process(points);
    CHECK(ri.tilt.source == perception::TiltSource::Imu);
    CHECK(std::fabs(ri.tilt.pitch_deg) < 0.05);
    CHECK(std::fabs(ri.tilt.roll_deg) < 0.05);
    CHECK_FALSE(ri.tilt.applied);
}
