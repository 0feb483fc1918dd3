// The pipeline on the real Ouster captures (static scenes): decoder -> ScanPoints -> pipeline.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "persontrack/io/pcap_scans.h"
#include "persontrack/ouster/metadata.h"
#include "persontrack/perception/pipeline.h"
#include "persontrack/perception/point_lut.h"
#include "persontrack/perception/supervoxel.h"
#include "scene_helpers.h"
#include "support/paths.h"

using namespace persontrack;
using namespace persontrack::perception;

namespace {

// The first complete scan of a capture, as the pipeline sees it.
bool first_scan(const std::string& base, ScanPoints& out) {
    const auto dir = pt_test::samples_dir();
    const auto info = ouster::load_metadata((dir / (base + ".json")).string());
    const auto lut = perception::make_point_lut(info);
    bool got = false;
    io::CaptureCallbacks cb;
    cb.on_scan = [&](const ouster::LidarScan& scan) {
        make_scan_points(scan, lut, out);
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
    // (a) With the classifier's person vote impossible (every object is background), the second
    //     pass has no moving point at all: the model covers the whole frame it was built from.
    // (b) With the classifier as shipped, the first scan does call some person-sized posts and
    //     bushes of these street scenes persons; that is the method's expected behaviour (one
    //     static scan cannot tell a post from a person standing still: 4.2.1 leaves both out of
    //     the model, and only the tracker's 3-scan confirmation and later motion tell them
    //     apart). So the second pass's moving points must all lie in the columns the first scan
    //     kept out around those objects (their ground-plane extent plus the 2r reach of the
    //     floor), none elsewhere, and no track is confirmed.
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
        // The model leaves out the frame's mixed pixels; the second pass must drop them too.
        p.mixed_pixels.while_tracking = true;
        p.debug = true;
        {
            auto all_background = p;
            all_background.classifier.min_points = 1 << 30;  // shape votes background for all
            Pipeline pipe(all_background);
            const FrameResult r0 = pipe.process(scan);
            CHECK(r0.persons == 0);
            CHECK(r0.background_voxels > 100);
            const FrameResult r1 = pipe.process(scan);
            CHECK(r1.moving_voxels == 0);
            CHECK(r1.moving_points == 0);
            CHECK(r1.tracks.empty());
        }
        Pipeline pipe(p);
        const FrameResult r0 = pipe.process(scan);
        const FrameResult r1 = pipe.process(scan);
        const float rho = p.background.radius_factor * p.voxel.radius;
        int moving = 0, outside_columns = 0;
        for (size_t i = 0; i < scan.range_m.size(); ++i) {
            const PointLabel l = r1.debug.point_labels[i];
            if (l == PointLabel::None || l == PointLabel::Background) continue;
            ++moving;  // a candidate of movement detection (moving, ground or person voxel)
            bool in_column = false;
            for (const DebugObject& o : r0.debug.objects) {
                // The centroid is within hypot(w, l) of every point of the object's extent.
                const float reach = std::hypot(o.width, o.length) + rho;
                in_column = in_column ||
                            (o.person && std::hypot(scan.x[i] - o.x, scan.y[i] - o.y) <= reach);
            }
            outside_columns += !in_column;
        }
        WARN(base << ": first scan classified " << r0.persons << " of " << r0.objects
                  << " objects person (static posts and bushes), " << moving
                  << " points moving on the same frame again");
        CHECK(r1.moving_points == moving);
        CHECK(outside_columns == 0);
        if (r0.persons == 0) CHECK(moving == 0);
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
        INFO(base);
        CHECK(pt_synth::window_search_matches_brute_force(scan, 211, 0.4f) > 20);
    }
}
