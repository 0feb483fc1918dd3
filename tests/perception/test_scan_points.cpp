// make_scan_points (float LUT, row runs) against the SDK's formula in double, as it was written
// before: xyz = range * direction + offset per staggered pixel, destaggered by (c + s) % w.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <string>

#include "persontrack/io/pcap_scans.h"
#include "persontrack/ouster/metadata.h"
#include "persontrack/ouster/xyz_lut.h"
#include "persontrack/perception/point_lut.h"
#include "persontrack/perception/scan_points.h"
#include "support/paths.h"

using namespace persontrack;
using namespace persontrack::perception;

namespace {

struct Reference {
    std::vector<double> x, y, z, range;
    std::vector<float> dx, dy, dz;
    std::vector<uint16_t> signal;
    std::vector<uint8_t> refl;
};

// The previous make_scan_points, per pixel in double.
Reference reference(const ouster::LidarScan& scan, const ouster::SensorInfo& info) {
    const ouster::XYZLut lut = ouster::make_xyz_lut(info);
    const int w = scan.w, h = scan.h;
    const size_t n = size_t(w) * h;
    Reference r{std::vector<double>(n), std::vector<double>(n),   std::vector<double>(n),
                std::vector<double>(n), std::vector<float>(n),    std::vector<float>(n),
                std::vector<float>(n),  std::vector<uint16_t>(n), std::vector<uint8_t>(n)};
    for (int row = 0; row < h; ++row) {
        const int s = ((info.pixel_shift_by_row[size_t(row)] % w) + w) % w;
        for (int c = 0; c < w; ++c) {
            const size_t src = size_t(row) * w + c, dst = size_t(row) * w + (c + s) % w;
            const double* d = &lut.direction[src * 3];
            const double* o = &lut.offset[src * 3];
            const double dn = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            r.dx[dst] = float(d[0] / dn);
            r.dy[dst] = float(d[1] / dn);
            r.dz[dst] = float(d[2] / dn);
            r.signal[dst] = scan.signal[src];
            r.refl[dst] = scan.reflectivity[src];
            const uint32_t mm = scan.range[src];
            if (mm == 0) continue;
            r.x[dst] = mm * d[0] + o[0];
            r.y[dst] = mm * d[1] + o[1];
            r.z[dst] = mm * d[2] + o[2];
            r.range[dst] =
                std::sqrt(r.x[dst] * r.x[dst] + r.y[dst] * r.y[dst] + r.z[dst] * r.z[dst]);
        }
    }
    return r;
}

// Every pixel identical to the double formula rounded to float: rays, channels, points and
// ranges (the offset is rebuilt from the column origin; its rounding, 1e-18 m, moves no float).
void check_points(const ouster::LidarScan& scan, const ouster::SensorInfo& info) {
    ScanPoints p;
    make_scan_points(scan, make_point_lut(info), p);
    const Reference r = reference(scan, info);
    REQUIRE(p.w == scan.w);
    REQUIRE(p.h == scan.h);
    for (size_t i = 0; i < r.x.size(); ++i) {
        REQUIRE(p.dir_x[i] == r.dx[i]);
        REQUIRE(p.dir_y[i] == r.dy[i]);
        REQUIRE(p.dir_z[i] == r.dz[i]);
        REQUIRE(p.signal[i] == r.signal[i]);
        REQUIRE(p.reflectivity[i] == r.refl[i]);
        INFO("pixel " << i << " range " << r.range[i]);
        REQUIRE(p.x[i] == float(r.x[i]));
        REQUIRE(p.y[i] == float(r.y[i]));
        REQUIRE(p.z[i] == float(r.z[i]));
        REQUIRE(p.range_m[i] == float(r.range[i]));
    }
}

const char* kCaptures[] = {"OS-1-32-G_v2.1.1_1024x10", "OS-0-32-U1_v2.2.0_1024x10",
                           "OS-2-128-U1_v2.3.0_1024x10", "OS-0-128-U1_v2.3.0_1024x10"};

}  // namespace

TEST_CASE("scan points: real captures give the SDK's double formula rounded to float, bit for bit",
          "[perception][scan_points][real]") {
    // The first scan of each capture, 32 and 128 beams of three models (different beam offsets
    // and shifts), against the formula in double the pipeline used before the float LUT.
    PT_REQUIRE_SAMPLES();
    for (const char* base : kCaptures) {
        INFO(base);
        const auto dir = pt_test::samples_dir();
        const auto info = ouster::load_metadata((dir / (std::string(base) + ".json")).string());
        bool got = false;
        io::CaptureCallbacks cb;
        cb.on_scan = [&](const ouster::LidarScan& scan) {
            check_points(scan, info);
            got = true;
            return false;
        };
        io::decode_capture((dir / (std::string(base) + ".pcap")).string(), info, cb);
        REQUIRE(got);
    }
}

TEST_CASE("scan points: every range count and every lidar mode of a 128-beam sensor",
          "[perception][scan_points][real]") {
    // Random ranges over the whole 19-bit field (0 = no return a fifth of the time) in the
    // 512, 1024 and 2048 column modes: the row runs of every destagger shift, the tails of runs
    // that are not a multiple of the vector step, and the far ranges (the largest products).
    PT_REQUIRE_SAMPLES();
    const auto dir = pt_test::samples_dir();
    auto info = ouster::load_metadata((dir / "OS-0-128-U1_v2.3.0_1024x10.json").string());
    std::mt19937 rng(17);
    for (int w : {512, 1024, 2048}) {
        INFO(w << " columns");
        info.columns_per_frame = w;
        ouster::LidarScan scan(w, info.pixels_per_column, false);
        for (size_t i = 0; i < scan.range.size(); ++i) {
            scan.range[i] = rng() % 5 == 0 ? 0 : rng() % (1u << 19);
            scan.signal[i] = uint16_t(rng());
            scan.reflectivity[i] = uint8_t(rng());
        }
        check_points(scan, info);
    }
}

TEST_CASE("scan points: another LUT or a scan it does not fit replaces the rays",
          "[perception][scan_points][real]") {
    // The rays are copied only when the LUT changes (ScanPoints::rays_from): two sensors of the
    // same mode into one ScanPoints give each its own rays; a scan of another mode than the
    // LUT's gives range 0 and no rays; the right mode again gives the rays and points back.
    PT_REQUIRE_SAMPLES();
    const auto dir = pt_test::samples_dir();
    const PointLut a =
        make_point_lut(ouster::load_metadata((dir / "OS-1-32-G_v2.1.1_1024x10.json").string()));
    const PointLut b =
        make_point_lut(ouster::load_metadata((dir / "OS-0-32-U1_v2.2.0_1024x10.json").string()));
    REQUIRE(a.dir_z != b.dir_z);
    ouster::LidarScan wrong(512, a.h, false), right(1024, a.h, false);
    std::fill(wrong.range.begin(), wrong.range.end(), 5000u);
    std::fill(right.range.begin(), right.range.end(), 5000u);
    ScanPoints p;
    make_scan_points(right, a, p);
    REQUIRE(p.dir_z == a.dir_z);
    make_scan_points(right, b, p);
    REQUIRE(p.dir_z == b.dir_z);
    make_scan_points(wrong, a, p);
    for (size_t i = 0; i < p.range_m.size(); ++i) {
        REQUIRE(p.range_m[i] == 0.f);
        REQUIRE(p.dir_z[i] == 0.f);
    }
    make_scan_points(right, a, p);
    REQUIRE(p.dir_z == a.dir_z);
    for (float r : p.range_m) REQUIRE(r > 4.9f);
}
