// The pipeline on the real Ouster captures (static scenes): decoder -> ScanPoints -> pipeline.
#include <algorithm>
#include <catch2/catch.hpp>
#include <string>

#include "persontrack/io/pcap_scans.h"
#include "persontrack/ouster/metadata.h"
#include "persontrack/ouster/xyz_lut.h"
#include "persontrack/perception/pipeline.h"
#include "persontrack/perception/supervoxel.h"
#include "support/paths.h"

using namespace persontrack;
using namespace persontrack::perception;

namespace {

// The first complete scan of a capture, as the pipeline sees it.
bool first_scan(const std::string& base, ScanPoints& out) {
    const auto dir = pt_test::samples_dir();
    const auto info = ouster::load_metadata((dir / (base + ".json")).string());
    const auto lut = ouster::make_xyz_lut(info);
    bool got = false;
    io::CaptureCallbacks cb;
    cb.on_scan = [&](const ouster::LidarScan& scan) {
        make_scan_points(scan, lut, info.pixel_shift_by_row, out);
        got = true;
        return false;
    };
    io::decode_capture((dir / (base + ".pcap")).string(), info, cb);
    return got;
}

const char* kCaptures[] = {"OS-1-32-G_v2.1.1_1024x10", "OS-2-32-U0_v2.0.0_1024x10",
                           "OS-0-32-U1_v2.2.0_1024x10", "OS-2-128-U1_v2.3.0_1024x10",
                           "OS-0-128-U1_v2.3.0_1024x10"};

}  // namespace

TEST_CASE("real captures: the model built from a frame finds no movement in it again",
          "[perception][real]") {
    // Issue 4's check on static scenes: background from the frame, then the same frame again.
    // With every object taken as background the second pass has no moving point at all; with
    // the classifier on, the only moving points are those of the objects the first scan left
    // out of the model as persons (these street scenes hold person-sized posts and bushes).
    PT_REQUIRE_SAMPLES();
    for (const char* base : kCaptures) {
        ScanPoints scan;
        REQUIRE(first_scan(base, scan));
        int valid = 0;
        for (float r : scan.range_m) valid += r > 0;
        INFO(base << ": " << valid << " returns");
        REQUIRE(valid > 1000);
        auto p = preset_params("default");
        p.background.calibration_scans = 0;
        p.debug = true;
        {
            auto all_background = p;
            all_background.classifier.min_points = 1 << 30;
            Pipeline pipe(all_background);
            const FrameResult r0 = pipe.process(scan);
            CHECK(r0.background_voxels > 100);
            const FrameResult r1 = pipe.process(scan);
            CHECK(r1.moving_voxels == 0);
            CHECK(r1.moving_points == 0);
            CHECK(r1.tracks.empty());
        }
        Pipeline pipe(p);
        const FrameResult r0 = pipe.process(scan);
        const FrameResult r1 = pipe.process(scan);
        int person_pixels = 0, moving_not_person = 0;
        for (size_t i = 0; i < scan.range_m.size(); ++i) {
            person_pixels += r0.debug.point_labels[i] == PointLabel::Person;
            const bool moving = r1.debug.point_labels[i] == PointLabel::Moving ||
                                r1.debug.point_labels[i] == PointLabel::Person ||
                                (r1.debug.point_labels[i] == PointLabel::Ground &&
                                 r0.debug.point_labels[i] != PointLabel::Ground);
            moving_not_person += moving && r0.debug.point_labels[i] != PointLabel::Person;
        }
        CHECK(r1.moving_points <= person_pixels);
        CHECK(moving_not_person == 0);
        CHECK(r1.tracks.empty());  // nothing is confirmed on the second scan
    }
}

TEST_CASE("real captures: window neighbour search equals brute force", "[perception][real]") {
    // On real beam geometry (azimuth offsets, beam origin offset) the row/column window still
    // finds exactly the points a brute-force radius search finds.
    PT_REQUIRE_SAMPLES();
    for (const char* base : kCaptures) {
        ScanPoints scan;
        REQUIRE(first_scan(base, scan));
        const ScanGeometry geom = make_scan_geometry(scan);
        std::vector<int> fast;
        int compared = 0;
        for (size_t seed = 0; seed < scan.range_m.size(); seed += 211) {
            if (scan.range_m[seed] < 0.3f) continue;
            window_neighbours(scan, geom, int(seed), 0.4f, fast);
            std::vector<int> brute;
            for (size_t p = 0; p < scan.range_m.size(); ++p) {
                if (scan.range_m[p] <= 0) continue;
                const float dx = scan.x[p] - scan.x[seed], dy = scan.y[p] - scan.y[seed],
                            dz = scan.z[p] - scan.z[seed];
                if (dx * dx + dy * dy + dz * dz <= 0.16f) brute.push_back(int(p));
            }
            std::sort(fast.begin(), fast.end());
            INFO(base << " seed " << seed << " range " << scan.range_m[seed]);
            REQUIRE(fast == brute);
            ++compared;
        }
        CHECK(compared > 20);
    }
}
