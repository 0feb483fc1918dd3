// The whole pipeline (Fig. 4.1) on rendered scenes: background model, movement, tracks, debug.
#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "persontrack/perception/pipeline.h"
#include "synth_scene.h"

using namespace persontrack::perception;

namespace {

struct Walker {
    float x0, y0, vx, vy;  // m, m/s
    Eigen::Vector2f at(int frame, float period = 0.1f) const {
        return {x0 + vx * frame * period, y0 + vy * frame * period};
    }
};

ScanPoints office_scan(const std::vector<Eigen::Vector2f>& persons, int frame) {
    pt_synth::Scene s;
    s.office();
    for (const auto& p : persons) s.person(p.x(), p.y());
    return pt_synth::render(s, {}, uint32_t(frame) * 7919u + 1u, uint16_t(frame));
}

int count_label(const FrameResult& r, PointLabel l) {
    int n = 0;
    for (auto x : r.debug.point_labels) n += x == l;
    return n;
}

}  // namespace

TEST_CASE("a static scene fed again yields no moving voxels", "[perception][pipeline]") {
    // Built from one scan (no calibration), the same scan again and new noisy renders of the
    // same room are entirely background.
    auto p = preset_params("default");
    p.background.calibration_scans = 0;
    Pipeline pipe(p);
    const ScanPoints first = office_scan({}, 0);
    const FrameResult r0 = pipe.process(first);
    CHECK(r0.background_ready);
    CHECK(r0.background_voxels > 1000);
    const FrameResult r1 = pipe.process(first);
    CHECK(r1.moving_voxels == 0);
    CHECK(r1.moving_points == 0);
    for (int f = 1; f < 4; ++f) {
        const FrameResult r = pipe.process(office_scan({}, f));
        CHECK(r.moving_voxels == 0);
        CHECK(r.tracks.empty());
    }
}

TEST_CASE("a walking person is tracked with one id", "[perception][pipeline]") {
    // Enters the view after calibration; confirmed on its 3rd scan as a person; stays one track
    // within 0.2 m of the truth on the ground plane.
    Pipeline pipe(preset_params("default"));
    const Walker w{1.5f, -2.f, 1.0f, 0.6f};
    int confirmed_frames = 0, frames_with_person = 0;
    uint32_t id = 0;
    for (int f = 0; f < 40; ++f) {
        const bool present = f >= 6;
        const Eigen::Vector2f truth = w.at(f - 6);
        const FrameResult r = pipe.process(office_scan(
            present ? std::vector<Eigen::Vector2f>{truth} : std::vector<Eigen::Vector2f>{}, f));
        if (!present) {
            CHECK(r.tracks.empty());
            continue;
        }
        ++frames_with_person;
        if (r.tracks.empty()) continue;
        REQUIRE(r.tracks.size() == 1);
        if (id == 0) id = r.tracks[0].id;
        CHECK(r.tracks[0].id == id);
        CHECK(std::hypot(r.tracks[0].x - truth.x(), r.tracks[0].y - truth.y()) < 0.2f);
        ++confirmed_frames;
    }
    CHECK(confirmed_frames >= frames_with_person - 4);
}

TEST_CASE("a person standing still at start-up stays out of the background",
          "[perception][pipeline]") {
    // Standing from the first scan on: after calibration their pixels are moving/person, none is
    // background, and they are tracked from the start.
    auto p = preset_params("default");
    p.debug = true;
    Pipeline pipe(p);
    const Eigen::Vector2f at(3.f, 1.f);
    int tracked_from = -1;
    FrameResult last;
    for (int f = 0; f < 12; ++f) {
        last = pipe.process(office_scan({at}, f));
        if (tracked_from < 0 && !last.tracks.empty()) tracked_from = f;
    }
    REQUIRE(last.background_ready);
    CHECK(tracked_from >= 0);
    CHECK(tracked_from <= 3);
    REQUIRE(last.tracks.size() == 1);
    CHECK(std::hypot(last.tracks[0].x - at.x(), last.tracks[0].y - at.y()) < 0.2f);
    // Pixels on the person (within their footprint, above the floor band) are not background.
    const ScanPoints scan = office_scan({at}, 99);
    int on_person = 0, background = 0;
    for (size_t i = 0; i < scan.range_m.size(); ++i) {
        if (scan.range_m[i] <= 0) continue;
        if (std::hypot(scan.x[i] - at.x(), scan.y[i] - at.y()) > 0.35f || scan.z[i] < -0.8f)
            continue;
        ++on_person;
        background += last.debug.point_labels[i] == PointLabel::Background;
    }
    CHECK(on_person > 100);
    CHECK(background == 0);
}

TEST_CASE("a person wrongly in the background is found once they move away",
          "[perception][pipeline]") {
    // During model creation nothing may be a person (a classifier that never says so), so the
    // standing person is background. After normal settings return, walking away makes them
    // a track, and their old place is retired from the model as it is now seen through.
    auto blind = preset_params("default");
    blind.classifier.min_points = 1 << 30;
    Pipeline pipe(blind);
    for (int f = 0; f < 5; ++f) pipe.process(office_scan({{3.f, 1.f}}, f));
    FrameResult r = pipe.process(office_scan({{3.f, 1.f}}, 5));
    REQUIRE(r.background_ready);
    CHECK(r.moving_voxels == 0);  // the person is part of the model
    const int model_before = r.background_voxels;
    pipe.set_params(preset_params("default"));
    const Walker w{3.f, 1.f, 0.f, -1.0f};
    bool tracked = false;
    for (int f = 1; f <= 25; ++f) {
        const Eigen::Vector2f truth = w.at(f);
        r = pipe.process(office_scan({truth}, 5 + f));
        for (const auto& t : r.tracks)
            if (std::hypot(t.x - truth.x(), t.y - truth.y()) < 0.3f) tracked = true;
    }
    CHECK(tracked);
    CHECK(r.background_voxels < model_before);  // the person's old voxels were retired
}

TEST_CASE("an empty office gives no person that persists", "[perception][pipeline]") {
    // No confirmed track and no tentative one at all over 30 scans of furniture and walls.
    auto p = preset_params("default");
    p.report_tentative = true;
    Pipeline pipe(p);
    for (int f = 0; f < 30; ++f) {
        const FrameResult r = pipe.process(office_scan({}, f));
        CHECK(r.tracks.empty());
        if (r.background_ready) CHECK(r.tentative.empty());
    }
}

TEST_CASE("two persons walking side by side give two tracks", "[perception][pipeline]") {
    for (const char* preset : {"paper", "default"}) {
        Pipeline pipe(preset_params(preset));
        FrameResult r;
        for (int f = 0; f < 20; ++f) {
            const float x = 1.5f + 0.1f * f;
            r = pipe.process(office_scan(f < 5 ? std::vector<Eigen::Vector2f>{}
                                               : std::vector<Eigen::Vector2f>{{x, -1.f}, {x, 0.2f}},
                                         f));
        }
        INFO(preset);
        // The paper's sensor-axis normals voter rejects frontal persons more often (it takes
        // their normals, all facing the sensor, for a wall), so only the default must keep both.
        if (std::string(preset) == "default")
            CHECK(r.tracks.size() == 2);
        else
            CHECK(r.tracks.size() >= 1);
    }
}

TEST_CASE("debug output lists objects, votes and point labels", "[perception][pipeline]") {
    // For the renderer: each object with voxels, dimensions, votes and label; per-point labels.
    auto p = preset_params("default");
    p.debug = true;
    Pipeline pipe(p);
    FrameResult r;
    for (int f = 0; f < 8; ++f)
        r = pipe.process(office_scan(f < 5 ? std::vector<Eigen::Vector2f>{}
                                           : std::vector<Eigen::Vector2f>{{2.5f + 0.1f * f, 0.5f}},
                                     f));
    REQUIRE(r.debug.point_labels.size() == size_t(r.debug.w * r.debug.h));
    CHECK(count_label(r, PointLabel::Person) > 50);
    CHECK(count_label(r, PointLabel::Background) > 10000);
    bool found = false;
    for (const auto& o : r.debug.objects) {
        if (!o.person) continue;
        found = true;
        CHECK(o.votes.shape == 1);
        CHECK(o.height > 1.0f);
        CHECK(!o.voxels.empty());
        for (int v : o.voxels) CHECK(r.debug.voxels[size_t(v)].points > 0);
    }
    CHECK(found);
}

TEST_CASE("reset forgets the model and presets are named", "[perception][pipeline]") {
    Pipeline pipe(preset_params("default"));
    pipe.process(office_scan({}, 0));
    pipe.reset();
    const FrameResult r = pipe.process(office_scan({}, 1));
    CHECK(r.timings.background_build > 0);  // a new model was created
    CHECK_THROWS_AS(preset_params("nonsense"), std::invalid_argument);
    CHECK(preset_params("paper").tracker.assignment == Assignment::Gnn);
}

TEST_CASE("every part of a scan's time is inside the total", "[perception][pipeline]") {
    // The view-motion check and the upkeep after tracking have their own timers; with the
    // detection stages they are parts of the total, so what bench reports outside them is >= 0.
    auto p = preset_params("default");
    p.background.calibration_scans = 0;
    Pipeline pipe(p);
    pipe.process(office_scan({}, 0));
    const Walker w{1.5f, -2.f, 1.0f, 0.6f};
    for (int f = 1; f < 4; ++f) {
        const StageTimings t = pipe.process(office_scan({w.at(f)}, f)).timings;
        CHECK(t.view_motion > 0);
        CHECK(t.upkeep >= 0);
        const double stages = t.view_motion + t.voxelize + t.background + t.segmentation +
                              t.classification + t.tracking + t.upkeep;
        CHECK(stages <= t.total + 1e-9);
    }
}
