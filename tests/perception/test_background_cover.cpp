// The background model's cover kernel (background_cover.h) against the loop it replaced
// (tests/support/previous_background_cover.h): every pixel's two range intervals equal to the
// bit after covering every voxel of real and simulated scans in order, plain, on a levelled
// view (floor voxels cut to a slab) and marked (the rebuild around retired voxels).
#include <catch2/catch.hpp>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include "persontrack/io/pcap_scans.h"
#include "persontrack/ouster/metadata.h"
#include "persontrack/perception/background_cover.h"
#include "persontrack/perception/params.h"
#include "persontrack/perception/point_lut.h"
#include "persontrack/perception/scan_geometry.h"
#include "persontrack/perception/supervoxel.h"
#include "persontrack/sim/simulator.h"
#include "support/paths.h"
#include "support/previous_background_cover.h"
#include "support/real_scans.h"

using namespace persontrack;
using namespace persontrack::perception;

namespace {

struct Variant {
    bool levelled = false;
    bool marked = false;
};

// Covers every voxel in order with both kernels and requires the same slots, bit for bit.
void check_same_cover(const ScanPoints& scan, ScanGeometry geom,
                      const std::vector<SuperVoxel>& voxels, const Variant& how) {
    const PipelineParams params = preset_params("default");
    const float rho = params.background.radius_factor * params.voxel.radius;
    const float floor_cover = params.background.floor_cover_m;
    geom.levelled = how.levelled;  // identity to_sensor: the same rows, floor voxels slab-cut
    const size_t n = scan.dir_x.size();
    std::vector<uint8_t> mark(n, 1);
    std::mt19937 rng(5);
    if (how.marked)
        for (auto& m : mark) m = rng() % 3 != 0;
    std::vector<RangeSlot> now(n), before(n);
    const PixelRays rays{scan.dir_x.data(), scan.dir_y.data(), scan.dir_z.data()};
    for (const SuperVoxel& v : voxels) {
        const bool slab = v.ground && geom.levelled && floor_cover > 0;
        cover_voxel(geom, rays, CoverVoxel{v.centre, v.seed, slab ? std::max(floor_cover, rho) : 0},
                    rho, how.marked ? mark.data() : nullptr, now.data());
        pt_previous::cover(geom, scan, v, rho, floor_cover, how.marked ? &mark : nullptr, before);
    }
    size_t covered = 0, two = 0;
    for (size_t p = 0; p < n; ++p) {
        INFO("pixel " << p << " of " << n);
        REQUIRE(std::memcmp(&now[p], &before[p], sizeof(RangeSlot)) == 0);
        covered += before[p].lo[0] <= before[p].hi[0];
        two += before[p].lo[1] <= before[p].hi[1];
    }
    // Not a comparison of two empty models: most pixels are covered, some twice.
    CHECK(covered > n / 4);
    CHECK(two > 0);
}

// The scan's voxels as the first scan makes them, floor voxels flagged.
std::vector<SuperVoxel> first_scan_voxels(const ScanPoints& scan, const ScanGeometry& geom) {
    const PipelineParams params = preset_params("default");
    VoxelScratch scratch;
    VoxelSet set;
    voxelize(scan, geom, params.voxel, nullptr, scratch, set);
    mark_ground(set, estimate_floor_z(set, params.voxel), params.voxel);
    return set.voxels;
}

// Centres anywhere along the rays, from inside the sphere (every row and column) to 25 m, so
// that windows cross the image's seam and cover all columns too.
std::vector<SuperVoxel> random_voxels(const ScanPoints& scan, int count) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> range(0.05f, 25.f), jitter(-0.1f, 0.1f);
    std::vector<SuperVoxel> out(static_cast<size_t>(count));
    for (SuperVoxel& v : out) {
        v.seed = int(rng() % scan.dir_x.size());
        const float r = range(rng);
        const size_t p = size_t(v.seed);
        v.centre = Eigen::Vector3f(scan.dir_x[p], scan.dir_y[p], scan.dir_z[p]) * r +
                   Eigen::Vector3f(jitter(rng), jitter(rng), jitter(rng));
        v.ground = rng() % 3 == 0;
    }
    return out;
}

void check_scan(const ScanPoints& scan) {
    const ScanGeometry geom = make_scan_geometry(scan);
    REQUIRE(geom.valid());
    const auto voxels = first_scan_voxels(scan, geom);
    REQUIRE(voxels.size() > 100);
    for (const Variant how : {Variant{false, false}, Variant{true, false}, Variant{false, true}}) {
        INFO("levelled " << how.levelled << ", marked " << how.marked);
        check_same_cover(scan, geom, voxels, how);
    }
    INFO("random centres");
    check_same_cover(scan, geom, random_voxels(scan, 300), Variant{true, false});
}

}  // namespace

TEST_CASE("background cover: real captures give the previous loop's intervals, bit for bit",
          "[perception][background][real]") {
    // The first scan of 32- and 128-beam captures of three models: every voxel the scan holds
    // (what creation covers), then random centres near and far.
    PT_REQUIRE_SAMPLES();
    for (const char* base :
         {"OS-1-32-G_v2.1.1_1024x10", "OS-2-128-U1_v2.3.0_1024x10", "OS-0-128-U1_v2.3.0_1024x10"}) {
        INFO(base);
        check_scan(pt_test::first_real_scan(base));
    }
}

TEST_CASE("background cover: a simulated OS-0-128 office at 512 and 2048 columns",
          "[perception][background][sim]") {
    // The modes the captures lack: 2048 columns (windows four times as wide as at 512, runs
    // split at the seam) and 512, in the two-persons office.
    const std::string path = (pt_test::source_dir() / "tools/scenarios/two-persons.yaml").string();
    std::ifstream in(path);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (const char* mode : {"512x10", "2048x10"}) {
        INFO(mode);
        std::string t = text;
        const std::string from = "  lidar_mode: 1024x10\n  profile: LEGACY\n";
        REQUIRE(t.find(from) != std::string::npos);
        t.replace(t.find(from), from.size(),
                  std::string("  metadata: builtin:OS-0-128\n  lidar_mode: ") + mode +
                      "\n  profile: RNG19_RFL8_SIG16_NIR16\n");
        sim::Simulator s(sim::parse_scenario(t, path), 1);
        sim::SimFrame f;
        s.frame(0, f);
        ScanPoints points;
        make_scan_points(f.scan, make_point_lut(s.info()), points);
        check_scan(points);
    }
}
