// What a start-up person hid (issue 16, the crowd's pillar on the `ouster` model): once revealed
// it never moves and the model's neighbouring voxels already cover it, so it never joins the
// model; with no surface of its own, every track whose ROI reached it handed it to segmentation
// (there a 1.25 m, 68-87 point object that the shape vote passed, tracked for 2 s).
#include <catch2/catch.hpp>
#include <cmath>

#include "persontrack/perception/background_model.h"
#include "persontrack/perception/movement.h"
#include "scene_helpers.h"

using namespace persontrack::perception;

namespace {

constexpr float kPillarX = 6.0f, kPillarY = 1.5f, kPillarR = 0.25f;

// The office with a pillar; with `person`, someone standing 0.6 m in front of the pillar and
// 0.2 m to its side, so that the pillar's rays beside the hidden ones still reach it.
ScanPoints pillar_scan(bool person, uint32_t seed) {
    pt_synth::Scene s;
    s.office();
    s.cylinder(kPillarX, kPillarY, kPillarR, kPillarR, s.floor_z, s.floor_z + 2.7f, 700, 120);
    if (person) s.person(kPillarX - 0.6f, kPillarY - 0.2f);
    return pt_synth::render(s, {}, seed, uint16_t(seed));
}

bool on_pillar(const ScanPoints& scan, size_t p) {
    return scan.range_m[p] > 0 &&
           std::hypot(scan.x[p] - kPillarX, scan.y[p] - kPillarY) < kPillarR + 0.05f;
}

}  // namespace

TEST_CASE("a covered surface revealed behind a start-up person is not handed over by ROIs",
          "[perception][background]") {
    // The model is made with the person in front of the pillar; then the person is gone for
    // 1.5 s (no ROI near: nothing moves). A track's ROI 0.6 m in front of the pillar must then
    // hand over none of the pillar returns the person hid that the model covers.
    auto p = preset_params("default");
    p.background.calibration_scans = 0;
    const ScanPoints first = pillar_scan(true, 1);
    const ScanGeometry geom = make_scan_geometry(first);
    VoxelScratch scratch;
    VoxelSet voxels;
    voxelize(first, geom, p.voxel, nullptr, scratch, voxels);
    mark_ground(voxels, pt_synth::Scene{}.floor_z, p.voxel);
    for (auto& v : voxels.voxels) v.sparse = v.count < p.voxel.min_points;
    std::vector<Object> objects;
    make_objects(first, voxels, geom, p.segmentation, objects);
    classify(objects, voxels, p.classifier, true);
    REQUIRE(std::count_if(objects.begin(), objects.end(),
                          [](const Object& o) { return o.person; }) == 1);
    AdaptiveBackground bg(p.background, p.voxel, p.tracker.roi_radius_m, p.frame_period_s);
    bg.create(first, geom, voxels, objects);
    REQUIRE(bg.ready());

    // The case is real: pillar returns the model covers but that have no surface of their own.
    const ScanPoints after = pillar_scan(false, 2);
    int covered_without_surface = 0;
    for (size_t px = 0; px < after.range_m.size(); ++px)
        covered_without_surface += on_pillar(after, px) &&
                                   first.range_m[px] < after.range_m[px] - 0.2f &&
                                   bg.model().is_background(int(px), after.range_m[px]) &&
                                   bg.model().surface_range(int(px)) == 0.f;
    REQUIRE(covered_without_surface >= 10);

    for (uint32_t seed = 3; seed < 18; ++seed) {
        const ScanPoints scan = pillar_scan(false, seed);
        bg.count_static(scan, detect_moving(scan, geom, bg.model(), {}, p).flags);
    }
    const ScanPoints scan = pillar_scan(false, 18);
    const RoiSphere roi{{kPillarX - 0.6f, kPillarY, -0.4f}, p.tracker.roi_radius_m};
    const MovingPoints m = detect_moving(scan, geom, bg.model(), {roi}, p);
    int handed_over = 0, covered = 0;
    for (size_t px = 0; px < scan.range_m.size(); ++px) {
        // What the person hid: pillar returns now, the person's then (nearer by more than 0.2 m).
        const bool hidden = first.range_m[px] > 0 && first.range_m[px] < scan.range_m[px] - 0.2f;
        if (!on_pillar(scan, px) || !hidden || !bg.model().is_background(int(px), scan.range_m[px]))
            continue;
        ++covered;
        handed_over += m.flags[px];
    }
    CHECK(covered >= 50);
    CHECK(handed_over == 0);
}
