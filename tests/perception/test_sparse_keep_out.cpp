// What stays out of the background model around a start-up person thinned by dropouts (dark
// cloth on the `ouster` model, issue 16): its sparse fragments belong to no object, and in the
// model each would make that person's rays static wherever it walks next.
#include <catch2/catch.hpp>

#include "persontrack/perception/background_model.h"
#include "scene_helpers.h"

using namespace persontrack::perception;

TEST_CASE("a start-up person's sparse fragments stay out of the background model",
          "[perception][background]") {
    pt_synth::Scene s;
    s.office();
    s.person(4.f, 0.5f, /*arms_out=*/true);
    const auto p = preset_params("default");
    ScanPoints scan = pt_synth::render(s);
    // Clustered dropouts on dark sleeves: of the arms held out (beyond the torso) only every
    // fourth column returns, too thin for a dense voxel, so they lie outside the body's object.
    int thinned = 0;
    for (int px = 0; px < scan.w * scan.h; ++px) {
        const float d = std::hypot(scan.x[px] - 4.f, scan.y[px] - 0.5f);
        if (scan.range_m[px] <= 0 || d < 0.3f || d > 1.2f || scan.z[px] < s.floor_z + 1.0f ||
            scan.z[px] > s.floor_z + 1.6f || (px % scan.w) % 4 == 0)
            continue;
        scan.range_m[px] = 0;
        ++thinned;
    }
    REQUIRE(thinned > 0);
    const ScanGeometry geom = make_scan_geometry(scan);
    VoxelScratch scratch;
    VoxelSet voxels;
    voxelize(scan, geom, p.voxel, nullptr, scratch, voxels);
    mark_ground(voxels, s.floor_z, p.voxel);
    for (auto& v : voxels.voxels) v.sparse = v.count < p.voxel.min_points;
    std::vector<Object> objects;
    make_objects(scan, voxels, geom, p.segmentation, objects);
    classify(objects, voxels, p.classifier, true);
    const auto persons =
        std::count_if(objects.begin(), objects.end(), [](const Object& o) { return o.person; });
    REQUIRE(persons == 1);

    AdaptiveBackground bg(p.background, p.voxel, p.tracker.roi_radius_m, p.frame_period_s);
    bg.create(scan, geom, voxels, objects);
    // A voxel joined the model when a live model voxel sits at its centre.
    auto in_model = [&](const SuperVoxel& v) {
        for (const BackgroundVoxel& b : bg.model().voxels())
            if (!b.retired && (b.centre - v.centre).norm() < 1e-4f) return true;
        return false;
    };
    int near_sparse = 0, near_in_model = 0, far_sparse = 0, far_in_model = 0;
    for (const SuperVoxel& v : voxels.voxels) {
        if (!v.sparse || v.ground) continue;
        const float d = std::hypot(v.centre.x() - 4.f, v.centre.y() - 0.5f);
        if (d < 0.8f) {
            ++near_sparse;
            near_in_model += in_model(v);
        } else if (d > 2.f) {
            ++far_sparse;
            far_in_model += in_model(v);
        }
    }
    CHECK(near_sparse > 0);  // the thinned legs do leave sparse fragments: the case is real
    CHECK(near_in_model == 0);
    // Sparse voxels elsewhere (far walls, edges of furniture) still build the model.
    CHECK(far_sparse > 0);
    CHECK(far_in_model == far_sparse);
}
