// `persontrack dump --format pcd` read back with PCL's own loader: the organized cloud has one
// point per pixel, NaN x y z where the pixel has no return (as PCL writes organized clouds),
// and the same coordinates as the CSV dump elsewhere.
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include "persontrack/sim/scenario.h"
#include "persontrack/sim/simulator.h"
#include "support/paths.h"

using namespace persontrack;

TEST_CASE("dump --format pcd is an organized cloud PCL loads, NaN where there is no return",
          "[cli][pcd]") {
    // Proves issue 20 item 11: pixels without a return were written as 0,0,0, points at the
    // sensor that PCL's filters keep.
    const auto dir = pt_test::scratch_dir("dump-pcd");
    const std::string stem = (dir / "demo").string();
    sim::Simulator s(
        sim::load_scenario(
            (pt_test::source_dir() / "tools" / "scenarios" / "demo-512x10.yaml").string()),
        1);
    sim::write_simulation(s, stem + ".pcap", "", stem + ".json", 2);
    const std::string bin = pt_test::persontrack_bin();
    REQUIRE(std::system(
                (bin + " dump " + stem + ".pcap --format pcd --out " + stem + ".pcd").c_str()) ==
            0);
    REQUIRE(std::system(
                (bin + " dump " + stem + ".pcap --format csv --out " + stem + ".csv").c_str()) ==
            0);

    pcl::PointCloud<pcl::PointXYZ> cloud;
    REQUIRE(pcl::io::loadPCDFile(stem + ".pcd", cloud) == 0);
    CHECK(cloud.width == 512);
    CHECK(cloud.height == 32);
    CHECK(cloud.isOrganized());
    CHECK_FALSE(cloud.is_dense);  // it has NaN points

    // The CSV rows are in the same (staggered, row-major) order: range 0 <-> NaN, else equal.
    std::ifstream csv(stem + ".csv");
    std::string line;
    std::getline(csv, line);
    size_t i = 0, no_return = 0, mismatched = 0;
    while (std::getline(csv, line)) {
        int row, col;
        unsigned range, refl, sig, nir;
        double x, y, z;
        REQUIRE(std::sscanf(line.c_str(), "%d,%d,%u,%u,%u,%u,%lf,%lf,%lf", &row, &col, &range,
                            &refl, &sig, &nir, &x, &y, &z) == 9);
        REQUIRE(i < cloud.size());
        const pcl::PointXYZ& p = cloud.at(col, row);  // organized: (column, row)
        if (range == 0) {
            ++no_return;
            mismatched += !(std::isnan(p.x) && std::isnan(p.y) && std::isnan(p.z));
        } else {
            mismatched +=
                std::abs(p.x - x) > 1e-5 || std::abs(p.y - y) > 1e-5 || std::abs(p.z - z) > 1e-5;
        }
        ++i;
    }
    CHECK(i == cloud.size());
    CHECK(no_return > 100);  // the simulator's dropouts and the sky: the case is exercised
    CHECK(mismatched == 0);
}
