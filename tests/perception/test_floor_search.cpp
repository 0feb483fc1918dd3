// The floor-tilt search (level_frame.h floor_up) against the search it replaced
// (tests/support/previous_floor_up.h): the same answer and the same "up" vector to the bit on the
// first scans of real captures and of simulated tilted and level mounts, and on voxel sets thinned
// so that samples weigh more than one voxel.
#include <catch2/catch.hpp>
#include <cstring>
#include <string>

#include "persontrack/io/pcap_scans.h"
#include "persontrack/ouster/metadata.h"
#include "persontrack/perception/level_frame.h"
#include "persontrack/perception/params.h"
#include "persontrack/perception/point_lut.h"
#include "persontrack/perception/scan_geometry.h"
#include "persontrack/perception/supervoxel.h"
#include "persontrack/sim/simulator.h"
#include "support/paths.h"
#include "support/previous_floor_up.h"
#include "support/real_scans.h"

using namespace persontrack;
using namespace persontrack::perception;

namespace {

// floor_up now and before on the same voxels: the same result, and `up` equal to the bit.
bool check_same_floor(const VoxelSet& voxels) {
    Eigen::Vector3f now(9, 9, 9), before(9, 9, 9);
    const bool a = floor_up(voxels, now);
    const bool b = pt_previous::floor::floor_up(voxels, before);
    REQUIRE(a == b);
    REQUIRE(std::memcmp(now.data(), before.data(), sizeof(float) * 3) == 0);
    return a;
}

VoxelSet first_scan_voxels(const ScanPoints& scan) {
    const PipelineParams params = preset_params("default");
    VoxelScratch scratch;
    VoxelSet set;
    voxelize(scan, make_scan_geometry(scan), params.voxel, nullptr, scratch, set);
    return set;
}

// The voxels, and copies repeated so that the search draws every k-th (weights k > 1).
int check_scan(const ScanPoints& scan) {
    VoxelSet set = first_scan_voxels(scan);
    REQUIRE(set.voxels.size() > 100);
    int found = check_same_floor(set);
    const std::vector<SuperVoxel> once = set.voxels;
    for (int copies = 2; copies <= 5; copies += 3) {
        set.voxels.clear();
        for (int k = 0; k < copies * 3; ++k)
            set.voxels.insert(set.voxels.end(), once.begin(), once.end());
        found += check_same_floor(set);
    }
    return found;
}

ScanPoints first_sim_scan(const std::string& scenario) {
    sim::Simulator s(sim::load_scenario(scenario), 1);
    sim::SimFrame f;
    s.frame(0, f);
    ScanPoints points;
    make_scan_points(f.scan, make_point_lut(s.info()), points);
    return points;
}

}  // namespace

TEST_CASE("floor search: tilted and level simulated mounts give the previous search's up vector",
          "[perception][level]") {
    // Pitched 12 and 20 degrees, rolled 10, in an office and a hall (a floor found), and level
    // offices (often no clear floor: the search declines, as before).
    int found = 0;
    for (const char* name : {"tilt-office-pitch20", "tilt-office-pitch12", "tilt-office-roll10",
                             "tilt-hall-pitch12"}) {
        INFO(name);
        found += check_scan(first_sim_scan(
            (pt_test::source_dir() / "tests/scenarios" / (std::string(name) + ".yaml")).string()));
    }
    CHECK(found >= 8);  // the tilted floors are found, so the comparison covers the fine search
    for (const char* name : {"two-persons", "baseline-2048x10"}) {
        INFO(name);
        check_scan(first_sim_scan(
            (pt_test::source_dir() / "tools/scenarios" / (std::string(name) + ".yaml")).string()));
    }
}

TEST_CASE("floor search: real captures give the previous search's answer, bit for bit",
          "[perception][level][real]") {
    PT_REQUIRE_SAMPLES();
    for (const char* base : {"OS-1-32-G_v2.1.1_1024x10", "OS-2-128-U1_v2.3.0_1024x10",
                             "OS-0-128-U1_v2.3.0_1024x10", "OS-2-32-U0_v2.0.0_1024x10"}) {
        INFO(base);
        check_scan(pt_test::first_real_scan(base));
    }
}
