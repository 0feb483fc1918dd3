// make_scan_geometry's beam altitudes (one asin a row, of the median direction) against the
// median of every pixel's asin as it was computed before: equal to the bit for the metadata of
// five real sensors and of every built-in model.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "persontrack/io/pcap_scans.h"
#include "persontrack/ouster/metadata.h"
#include "persontrack/perception/point_lut.h"
#include "persontrack/perception/scan_geometry.h"
#include "persontrack/perception/scan_points.h"
#include "persontrack/sim/builtin_sensors.h"
#include "support/paths.h"

using namespace persontrack;
using namespace persontrack::perception;

namespace {

// The altitudes as make_scan_geometry computed them before (git f1b5f44).
std::vector<float> previous_altitudes(const ScanPoints& scan) {
    std::vector<float> out(size_t(scan.h));
    const int w = scan.w;
    for (int r = 0; r < scan.h; ++r) {
        std::vector<float> a(static_cast<size_t>(w));
        for (int c = 0; c < w; ++c)
            a[size_t(c)] = std::asin(std::clamp(scan.dir_z[size_t(r) * w + c], -1.f, 1.f));
        std::nth_element(a.begin(), a.begin() + w / 2, a.end());
        out[size_t(r)] = a[size_t(w / 2)];
    }
    return out;
}

// A scan's directions as make_scan_points gives them (the LUT's destaggered rays).
ScanPoints rays_of(const ouster::SensorInfo& info) {
    const PointLut lut = make_point_lut(info);
    ScanPoints points;
    points.resize(lut.w, lut.h);
    points.dir_x = lut.dir_x;
    points.dir_y = lut.dir_y;
    points.dir_z = lut.dir_z;
    return points;
}

void check_altitudes(const ScanPoints& scan) {
    REQUIRE(scan.h > 1);
    const ScanGeometry g = make_scan_geometry(scan);
    const std::vector<float> before = previous_altitudes(scan);
    REQUIRE(g.altitude.size() == before.size());
    REQUIRE(std::memcmp(g.altitude.data(), before.data(), before.size() * sizeof(float)) == 0);
    // Not all one row: the beams span the model's field of view.
    CHECK(before.front() != before.back());
}

}  // namespace

TEST_CASE("scan geometry: beam altitudes equal the per-pixel median, real captures",
          "[perception][geometry][real]") {
    PT_REQUIRE_SAMPLES();
    for (const char* base :
         {"OS-1-32-G_v2.1.1_1024x10", "OS-2-128-U1_v2.3.0_1024x10", "OS-0-128-U1_v2.3.0_1024x10",
          "OS-2-32-U0_v2.0.0_1024x10", "OS-0-32-U1_v2.2.0_1024x10"}) {
        INFO(base);
        const auto dir = pt_test::samples_dir();
        check_altitudes(
            rays_of(ouster::load_metadata((dir / (std::string(base) + ".json")).string())));
    }
}

TEST_CASE("scan geometry: beam altitudes equal the per-pixel median, built-in sensors",
          "[perception][geometry]") {
    for (const sim::BuiltinSensor& b : sim::builtin_sensors()) {
        INFO(b.model);
        check_altitudes(rays_of(ouster::parse_metadata(b.metadata_json)));
    }
}
