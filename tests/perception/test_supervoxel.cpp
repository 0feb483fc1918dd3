// Super-voxels (Alg. 1): size bound, statistics, ground removal, window search vs brute force.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "persontrack/perception/scan_geometry.h"
#include "persontrack/perception/supervoxel.h"
#include "scene_helpers.h"

using namespace persontrack::perception;

namespace {

ScanPoints office_with_person() {
    pt_synth::Scene s;
    s.office();
    s.person(3.f, -1.f);
    return pt_synth::render(s);
}

}  // namespace

TEST_CASE("voxels never exceed 2r and every point lies within r of its search point",
          "[perception][voxel]") {
    // Proves Algorithm 1's bound: voxel extent <= 2r = 0.4 m, centre = search point.
    const ScanPoints scan = office_with_person();
    const ScanGeometry geom = make_scan_geometry(scan);
    VoxelParams vp;
    VoxelScratch scratch;
    VoxelSet set;
    voxelize(scan, geom, vp, nullptr, scratch, set);
    REQUIRE(set.voxels.size() > 300);
    size_t covered = 0;
    for (const auto& v : set.voxels) {
        CHECK(v.dims().maxCoeff() <= 2 * vp.radius + 1e-4f);
        for (int k = 0; k < v.count; ++k) {
            const int p = set.members[size_t(v.first + k)];
            const Eigen::Vector3f q(scan.x[p], scan.y[p], scan.z[p]);
            REQUIRE((q - v.centre).norm() <= vp.radius + 1e-4f);
        }
        covered += size_t(v.count);
    }
    // Every valid return belongs to exactly one voxel.
    size_t valid = 0;
    for (float r : scan.range_m) valid += r >= vp.min_range;
    CHECK(covered == valid);
    CHECK(set.members.size() == valid);
}

TEST_CASE("voxel statistics: means, variances and a wall's normal", "[perception][voxel]") {
    // A wall facing the sensor along x must give voxel normals along x and exact signal means.
    pt_synth::Scene s;
    s.floor = false;
    s.box(5.f, -2.f, -1.f, 5.1f, 2.f, 1.f, 800, 120);
    const ScanPoints scan = pt_synth::render(s);
    const ScanGeometry geom = make_scan_geometry(scan);
    VoxelScratch scratch;
    VoxelSet set;
    voxelize(scan, geom, VoxelParams{}, nullptr, scratch, set);
    REQUIRE(!set.voxels.empty());
    int checked = 0;
    for (const auto& v : set.voxels) {
        if (v.count < 6) continue;
        CHECK(v.mean_signal == Approx(800).epsilon(0.05));
        if (v.normal.squaredNorm() == 0.f) continue;  // points on one beam: a line, no plane
        CHECK(std::fabs(v.normal.x()) > 0.95f);
        CHECK(v.mean_refl == Approx(120).margin(3));
        CHECK(v.var_signal > 0);
        ++checked;
    }
    CHECK(checked > 20);
}

TEST_CASE("ground voxels are found and removed by normal and height", "[perception][voxel]") {
    // The floor estimate is the floor's height, and no voxel near it survives as non-ground.
    const ScanPoints scan = office_with_person();
    const ScanGeometry geom = make_scan_geometry(scan);
    VoxelParams vp;
    VoxelScratch scratch;
    VoxelSet set;
    voxelize(scan, geom, vp, nullptr, scratch, set);
    const float floor_z = estimate_floor_z(set, vp);
    REQUIRE(floor_z == Approx(-1.2f).margin(0.03));
    mark_ground(set, floor_z, vp);
    int ground = 0, person_kept = 0;
    for (const auto& v : set.voxels) {
        if (v.ground) {
            ++ground;
            CHECK(v.mean.z() < floor_z + vp.ground_max_height);
            continue;
        }
        // What is left near the floor must be vertical structure (walls, legs), not floor.
        if (v.mean.z() < floor_z + 0.1f && v.count >= 3) CHECK(std::fabs(v.normal.z()) < 0.9f);
        if ((v.mean.head<2>() - Eigen::Vector2f(3.f, -1.f)).norm() < 0.4f) ++person_kept;
    }
    CHECK(ground > 100);
    CHECK(person_kept >= 4);  // the person's own voxels are not ground
}

TEST_CASE("window neighbour search equals a brute-force radius search (synthetic)",
          "[perception][voxel]") {
    // The organised-image window must not miss any point a kd-tree radius search would find.
    const ScanPoints scan = office_with_person();
    const int compared = pt_synth::window_search_matches_brute_force(scan, 97, 0.4f);
    CHECK(compared > 200);
}
