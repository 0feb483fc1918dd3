// Issue 20, "a sensor that moves": the view-motion detector on constructed range images and IMU
// samples, the pipeline on simulated moving sensors, and on the SDK's capture of a moving sensor.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "persontrack/io/pcap_scans.h"
#include "persontrack/ouster/imu_packet.h"
#include "persontrack/ouster/metadata.h"
#include "persontrack/perception/pipeline.h"
#include "persontrack/perception/point_lut.h"
#include "persontrack/perception/view_motion.h"
#include "persontrack/sim/simulator.h"
#include "support/paths.h"

using namespace persontrack;
using namespace persontrack::perception;

namespace {

constexpr int kW = 256, kH = 32;

// A static "room": per pixel a smooth range (3-12 m) depending on row and column, plus noise.
std::vector<float> room(std::mt19937& rng, int shift_cols = 0, float noise = 0.01f) {
    std::normal_distribution<float> n(0.f, noise);
    std::vector<float> r(size_t(kW) * kH);
    for (int row = 0; row < kH; ++row)
        for (int c = 0; c < kW; ++c) {
            const int cc = ((c + shift_cols) % kW + kW) % kW;
            const float base = 3.f + 9.f * float((cc * 7 + row * 3) % 64) / 64.f;
            r[size_t(row) * kW + c] = base + n(rng);
        }
    return r;
}

// A person-sized blob: pixels [c0, c0 + cols) of every row at 2 m.
void blob(std::vector<float>& r, int c0, int cols) {
    for (int row = 0; row < kH; ++row)
        for (int c = c0; c < c0 + cols; ++c) r[size_t(row) * kW + size_t(c % kW)] = 2.f;
}

ImuReading imu_at(double t_s, const float accel[3], const float gyro[3]) {
    ImuReading s;
    s.time_ns = uint64_t(100e9 + t_s * 1e9);
    for (int k = 0; k < 3; ++k) {
        s.accel_g[k] = accel[k];
        s.gyro_dps[k] = gyro[k];
    }
    return s;
}

}  // namespace

TEST_CASE("view motion: a still view with noise and a walking person never counts as moving",
          "[perception][view_motion]") {
    // 1 cm range noise on every pixel and a 12-column "person" (5 % of the image) walking
    // across: local change only, so the view never moves and the shares stay small.
    std::mt19937 rng(1);
    ViewMotion vm;
    for (int i = 0; i < 200; ++i) {
        auto r = room(rng);
        blob(r, 3 * i, 12);
        const ViewMotionResult v = vm.update(r);
        INFO("scan " << i << " changed " << v.changed_share << " step " << v.step_share);
        CHECK_FALSE(v.moving);
        CHECK(v.changed_share < 0.15f);
        CHECK(v.moves == 0);
    }
}

TEST_CASE("view motion: a turned view is moving at once, settles after still scans, and once",
          "[perception][view_motion]") {
    // The image shifts by 4 columns (a few degrees) at scan 10 and stays: moving begins with
    // that scan; the next scans agree with each other, so after still_scans it settles (the
    // caller rebuilds) and stays still, with one move counted.
    std::mt19937 rng(2);
    ViewMotionParams p;
    ViewMotion vm(p);
    int started_at = -1, settled_at = -1;
    for (int i = 0; i < 40; ++i) {
        const ViewMotionResult v = vm.update(room(rng, i >= 10 ? 4 : 0));
        if (v.started) started_at = i;
        if (v.settled) settled_at = i;
        CHECK(v.moving == (i >= 10 && i < 10 + p.still_scans));
        CHECK(v.moves == (i >= 10 ? 1 : 0));
    }
    CHECK(started_at == 10);
    CHECK(settled_at == 10 + p.still_scans);
}

TEST_CASE("view motion: a view that keeps shaking never settles, and disabled it never moves",
          "[perception][view_motion]") {
    std::mt19937 rng(3);
    ViewMotion vm, off(ViewMotionParams{false});
    for (int i = 0; i < 30; ++i) {
        const auto r = room(rng, i >= 5 ? (i % 2 ? 3 : -3) : 0);  // shaking from scan 5 on
        const ViewMotionResult v = vm.update(r);
        CHECK(v.moving == (i >= 5));
        CHECK_FALSE(v.settled);
        CHECK_FALSE(off.update(r).moving);
    }
}

TEST_CASE("view motion: a lasting change of part of the scene joins the reference",
          "[perception][view_motion]") {
    // A cabinet appears (8 % of the image) and stays: no move, and after absorb_scans the
    // changed share vs the reference drops back to the noise level.
    std::mt19937 rng(4);
    ViewMotionParams p;
    ViewMotion vm(p);
    float early = 0, late = 1;
    for (int i = 0; i < 10 + p.absorb_scans + 5; ++i) {
        auto r = room(rng);
        if (i >= 10) blob(r, 100, 20);
        const ViewMotionResult v = vm.update(r);
        CHECK_FALSE(v.moving);
        if (i == 12) early = v.changed_share;
        late = v.changed_share;
    }
    CHECK(early > 0.06f);
    CHECK(late < 0.01f);
}

TEST_CASE("view motion: the IMU tells a turn and a knock, not bias, noise or a small hum",
          "[perception][view_motion]") {
    // 100 Hz samples; range images stay identical so only the IMU can speak. A gyro bias of
    // 1.4 deg/s with 0.5 deg/s noise (seen on real OS sensors at rest) and accelerometer noise of
    // 0.01 g are quiet; so is a 0.02-degree 15 Hz hum. A 5-degree turn within 0.3 s, and a knock
    // of 0.2 g, are moving.
    std::mt19937 rng(5);
    std::normal_distribution<float> n(0.f, 1.f);
    const auto still = room(rng, 0, 0.f);
    auto run = [&](auto gyro_of, auto accel_of, int scans) {
        ViewMotion vm;
        int moving_scans = 0;
        for (int s = 0; s < scans; ++s) {
            for (int k = 0; k < 10; ++k) {
                const double t = s * 0.1 + k * 0.01;
                float g[3], a[3];
                gyro_of(t, g);
                accel_of(t, a);
                vm.add_imu(imu_at(t, a, g));
            }
            moving_scans += vm.update(still).moving;
        }
        return moving_scans;
    };
    auto noisy_gyro = [&](double, float g[3]) {
        for (int k = 0; k < 3; ++k) g[k] = 1.4f * (k == 0) + 0.5f * n(rng);
    };
    auto noisy_accel = [&](double, float a[3]) {
        for (int k = 0; k < 3; ++k) a[k] = (k == 2 ? 1.f : 0.f) + 0.01f * n(rng);
    };
    CHECK(run(noisy_gyro, noisy_accel, 100) == 0);
    auto hum = [&](double t, float g[3]) {
        noisy_gyro(t, g);
        g[1] += float(0.02 * 2 * M_PI * 15 * std::cos(2 * M_PI * 15 * t));  // d/dt of 0.02 sin
    };
    CHECK(run(hum, noisy_accel, 100) == 0);
    auto turn = [&](double t, float g[3]) {
        noisy_gyro(t, g);
        if (t >= 3.0 && t < 3.3) g[2] += 5.f / 0.3f;
    };
    CHECK(run(turn, noisy_accel, 40) >= 1);
    auto knock = [&](double t, float a[3]) {
        noisy_accel(t, a);
        if (t >= 3.0 && t < 3.05) a[0] += 0.2f;
    };
    CHECK(run(noisy_gyro, knock, 40) >= 1);
}

// ---------------------------------------------------------------------------------------------
// The pipeline on simulated moving sensors.

namespace {

std::string moving_scenario(const std::string& name) {
    return (pt_test::source_dir() / "tests" / "scenarios" / (name + ".yaml")).string();
}

struct FrameLog {
    FrameResult result;
    sim::FrameTruth truth;
};

// Every frame of a scenario through make_scan_points + Pipeline, IMU samples (from the
// simulated IMU packets) fed between scans as the daemon and replay do.
std::vector<FrameLog> run_pipeline(sim::Scenario sc, PipelineParams params, bool imu,
                                   int frames = -1) {
    sim::Simulator s(std::move(sc), 1);
    const auto lut = perception::make_point_lut(s.info());
    params.frame_period_s = float(s.frame_period_s());
    Pipeline pipe(params);
    sim::SimFrame f;
    ScanPoints points;
    std::vector<FrameLog> out;
    const int n = frames < 0 ? s.frame_count() : frames;
    for (int i = 0; i < n; ++i) {
        s.frame(i, f);
        if (imu)
            for (const auto& d : s.datagrams(f))
                if (auto smp = ouster::parse_imu_packet(d.payload.data(), d.payload.size()))
                    pipe.add_imu(imu_reading(*smp));
        make_scan_points(f.scan, lut, points);
        out.push_back({pipe.process(points), f.truth});
    }
    return out;
}

// Reported tracks (not coasting) farther than 1 m from every truth person: false persons.
int false_persons(const FrameLog& f) {
    int n = 0;
    for (const auto& t : f.result.tracks) {
        if (t.state == TrackState::Coasting) continue;
        bool near = false;
        for (const auto& p : f.truth.persons) near = near || std::hypot(t.x - p.x, t.y - p.y) < 1.0;
        n += !near;
    }
    return n;
}

bool tracks_person(const FrameLog& f) {
    for (const auto& t : f.result.tracks)
        for (const auto& p : f.truth.persons)
            if (t.state == TrackState::Confirmed && std::hypot(t.x - p.x, t.y - p.y) < 0.5)
                return true;
    return false;
}

// Frame index of the first frame in [from, to) where pred holds, or -1.
template <class Pred>
int first_frame(const std::vector<FrameLog>& log, int from, int to, Pred pred) {
    for (int i = from; i < std::min(to, int(log.size())); ++i)
        if (pred(log[size_t(i)])) return i;
    return -1;
}

bool moving(const FrameLog& f) { return f.result.view_moving; }

// Common checks of a moving-sensor run: still before `onset`, moving within 3 frames of it,
// nothing reported while moving, no more false persons from `onset` on than after the first
// start, one move, the walker tracked again within 2 s of the view settling. Returns the first
// frame still again.
int check_moving_run(const std::vector<FrameLog>& log, int onset, int min_moving_until) {
    const int n = int(log.size());
    CHECK(first_frame(log, 0, onset, moving) == -1);
    CHECK(first_frame(log, 30, onset, tracks_person) >= 0);  // tracked before the event
    const int began = first_frame(log, onset, n, moving);
    CHECK(began >= onset);
    CHECK(began <= onset + 3);
    const int settled = first_frame(log, began, n, [](const FrameLog& f) { return !moving(f); });
    REQUIRE(settled > 0);
    CHECK(settled >= min_moving_until);
    for (int i = began; i < settled; ++i) CHECK(log[size_t(i)].result.tracks.empty());
    int false_tracks = 0;
    std::string where;
    for (int i = onset; i < n; ++i)
        if (const int k = false_persons(log[size_t(i)])) {
            false_tracks += k;
            where += " " + std::to_string(i);
        }
    // The rebuilt background is a fresh start: at most as many false persons as the same run
    // had after its first start (this scenario's walker leaves one at ~4 s), none from the move.
    int false_at_start = 0;
    for (int i = 0; i < onset; ++i) false_at_start += false_persons(log[size_t(i)]);
    INFO("false persons at frames" << where << "; moving from " << began << " to " << settled
                                   << "; after the first start " << false_at_start);
    CHECK(false_tracks <= false_at_start);
    CHECK(log.back().result.view_moves == 1);
    const int again = first_frame(log, settled, n, tracks_person);
    INFO("moving from " << began << ", still again at " << settled << ", tracked at " << again);
    CHECK(again >= settled);
    CHECK(again <= settled + 20);
    int tracked = 0;
    for (int i = again; i < n; ++i) tracked += tracks_person(log[size_t(i)]);
    CHECK(tracked >= 0.9 * (n - again));
    return settled;
}

}  // namespace

TEST_CASE("sensor-bumped: the turned view is reported, no false person, tracking resumes",
          "[perception][view_motion][sim]") {
    // The sensor turns 5 degrees at 12 s (frame 120) within 0.3 s. With the IMU packets and with
    // the lidar alone the view is moving from the turn, nothing is reported until it is still
    // again and the background is rebuilt, the shifted furniture never becomes a person, and the
    // walker is tracked again within 2 s. Without the detector (the code before issue 20) the
    // old background no longer fits and false persons appear at the shifted furniture (5 frames
    // after the turn against 1 before it): this test would fail there.
    const auto sc = sim::load_scenario(moving_scenario("sensor-bumped"));
    for (bool imu : {true, false}) {
        INFO("IMU packets " << (imu ? "fed" : "absent"));
        const auto log = run_pipeline(sc, preset_params("default"), imu);
        check_moving_run(log, 120, 123);
    }
    auto off = preset_params("default");
    off.view_motion.enabled = false;
    const auto blind = run_pipeline(sc, off, false);
    int false_tracks = 0, false_at_start = 0;
    for (size_t i = 0; i < blind.size(); ++i)
        (i < 120 ? false_at_start : false_tracks) += false_persons(blind[i]);
    INFO("without the check: " << false_at_start << " false before the turn, " << false_tracks
                               << " after it");
    CHECK(false_tracks > false_at_start);
}

TEST_CASE("sensor-vibrating: a strong vibration blanks the view, a weak one does not",
          "[perception][view_motion][sim]") {
    // 1 degree at 8 Hz from 10 s to 15 s: the points 10 m away swing by 17 cm, more than the
    // background tolerates. Moving from the start of the vibration until after its end, with
    // and without IMU, then tracking resumes. 0.02 degrees at 15 Hz over the whole run (3 mm at
    // 10 m, under the range noise) never counts as moving and the walker is tracked throughout.
    auto sc = sim::load_scenario(moving_scenario("sensor-vibrating"));
    for (bool imu : {true, false}) {
        INFO("IMU packets " << (imu ? "fed" : "absent"));
        const auto log = run_pipeline(sc, preset_params("default"), imu, 220);
        check_moving_run(log, 100, 150);
    }
    sc.sensor.motion.vibration = sim::SensorVibration{0.02, 15, 0, 1e9};
    const auto log = run_pipeline(sc, preset_params("default"), true, 200);
    int tracked = 0;
    for (const auto& f : log) {
        CHECK_FALSE(f.result.view_moving);
        tracked += tracks_person(f);
    }
    CHECK(log.back().result.view_moves == 0);
    CHECK(tracked >= 150);
}

TEST_CASE("real capture of a moving sensor: no person at any scan, the motion is reported",
          "[perception][view_motion][real]") {
    // The SDK's OS-1-128 capture of a moving sensor (3 scans, 30 IMU packets): without the
    // detector the third scan reports two confirmed "persons" (checked below, so this test
    // proves the fix); with it, scans 2 and 3 are moving and report nothing, IMU or not.
    PT_REQUIRE_SAMPLES();
    const auto dir = pt_test::samples_dir() / "sdk-tests";
    const auto info = ouster::load_metadata((dir / "OS-1-128_v2.3.0_1024x10.json").string());
    const auto lut = perception::make_point_lut(info);
    auto replay = [&](PipelineParams params, bool imu) {
        params.frame_period_s = 0.1f;
        Pipeline pipe(params);
        ScanPoints points;
        std::vector<FrameResult> out;
        io::CaptureCallbacks cb;
        if (imu)
            cb.on_imu = [&](const io::UdpDatagram&, const ouster::ImuSample& s) {
                pipe.add_imu(imu_reading(s));
            };
        cb.on_scan = [&](const ouster::LidarScan& scan) {
            make_scan_points(scan, lut, points);
            out.push_back(pipe.process(points));
            return true;
        };
        io::decode_capture((dir / "OS-1-128_v2.3.0_1024x10_lb_n3.pcap").string(), info, cb);
        return out;
    };
    auto confirmed = [](const FrameResult& r) {
        int n = 0;
        for (const auto& t : r.tracks) n += t.state == TrackState::Confirmed;
        return n;
    };
    auto off = preset_params("default");
    off.view_motion.enabled = false;
    const auto before = replay(off, true);
    REQUIRE(before.size() == 3);
    CHECK(confirmed(before[2]) >= 1);
    for (bool imu : {true, false}) {
        INFO("IMU packets " << (imu ? "fed" : "absent"));
        const auto after = replay(preset_params("default"), imu);
        REQUIRE(after.size() == 3);
        for (const auto& r : after) CHECK(confirmed(r) == 0);
        CHECK(after[1].view_moving);
        CHECK(after[2].view_moving);
        CHECK(after[2].view_moves == 1);
    }
}

TEST_CASE("measure view motion shares on the scenarios", "[.measure]") {
    for (const char* name : {"sensor-bumped", "sensor-vibrating"}) {
        auto sc = sim::load_scenario(moving_scenario(name));
        const auto log = run_pipeline(sc, preset_params("default"), true);
        for (size_t i = 0; i < log.size(); ++i)
            if (log[i].result.view_moving || i % 20 == 0)
                WARN(name << " " << i << " moving " << log[i].result.view_moving << " moves "
                          << log[i].result.view_moves << " tracks " << log[i].result.tracks.size()
                          << " false " << false_persons(log[i]));
    }
}

TEST_CASE("measure view motion shares on the suite", "[.measure]") {
    for (const char* name :
         {"sensor-bumped", "sensor-vibrating", "near-sensor", "crowd", "empty", "baseline",
          "two-persons", "poses", "occlusion", "non-person", "standing-start"}) {
        const bool mine = std::string(name).rfind("sensor-", 0) == 0;
        const std::string path =
            mine ? moving_scenario(name)
                 : (pt_test::source_dir() / "tools" / "scenarios" / (std::string(name) + ".yaml"))
                       .string();
        sim::Simulator s(sim::load_scenario(path), 1);
        const auto lut = perception::make_point_lut(s.info());
        sim::SimFrame f;
        ScanPoints points;
        ViewMotion vm;
        float max_ref = 0, max_step = 0;
        int moving = 0;
        for (int i = 0; i < s.frame_count(); ++i) {
            s.frame(i, f);
            make_scan_points(f.scan, lut, points);
            const auto v = vm.update(points.range_m);
            if (mine && (v.moving || v.changed_share > 0.05f))
                WARN(name << " " << i << " ref " << v.changed_share << " step " << v.step_share
                          << " moving " << v.moving);
            if (!v.moving) {
                max_ref = std::max(max_ref, v.changed_share);
                max_step = std::max(max_step, v.step_share);
            }
            moving += v.moving;
        }
        WARN(name << ": max ref " << max_ref << " max step " << max_step << " moving scans "
                  << moving);
    }
}
