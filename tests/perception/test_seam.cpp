// Issue 14: an object across the destaggered image's first and last column is one object, and
// its track keeps its id (tests/scenarios/seam-circle.yaml: a person circling the sensor).
#include <catch2/catch.hpp>
#include <cmath>
#include <set>
#include <string>

#include "persontrack/perception/point_lut.h"
#include "persontrack/perception/pipeline.h"
#include "persontrack/sim/simulator.h"
#include "support/paths.h"

using namespace persontrack;

TEST_CASE("a person crossing the image seam stays one object with one track id",
          "[perception][seam][sim]") {
    // Every frame the person stands within 20 columns of the seam, the objects near them are
    // counted (one, never two halves) and the confirmed track there is the same id throughout.
    sim::Simulator sim(
        sim::load_scenario(
            (pt_test::source_dir() / "tests" / "scenarios" / "seam-circle.yaml").string()),
        1);
    const perception::PointLut lut = perception::make_point_lut(sim.info());
    auto params = perception::preset_params("default");
    params.debug = true;
    perception::Pipeline pipe(params);
    sim::SimFrame frame;
    perception::ScanPoints points;
    const int w = sim.info().columns_per_frame;
    // Azimuth of the seam: where column 0 of the destaggered image looks (middle row).
    int at_seam = 0, split = 0, tracked_at_seam = 0;
    std::set<uint32_t> ids;
    for (int i = 0; i < 200; ++i) {
        sim.frame(i, frame);
        perception::make_scan_points(frame.scan, lut, points);
        const perception::FrameResult r = pipe.process(points);
        const size_t mid = size_t(points.h / 2) * w;
        const double seam = std::atan2(points.dir_y[mid], points.dir_x[mid]);
        const double step = 2 * M_PI / w;
        REQUIRE(frame.truth.persons.size() == 1);
        const sim::ObjectTruth& t = frame.truth.persons[0];
        if (!t.visible || i < 10) continue;
        double d = std::atan2(t.y, t.x) - seam;
        d = std::atan2(std::sin(d), std::cos(d));
        for (const perception::TrackOutput& o : r.tracks)
            if (o.state == perception::TrackState::Confirmed &&
                std::hypot(o.x - t.x, o.y - t.y) < 0.5)
                ids.insert(o.id);
        if (std::fabs(d) > 20 * step) continue;
        ++at_seam;
        int near = 0;
        for (const perception::DebugObject& o : r.debug.objects)
            near += o.points >= 10 && std::hypot(o.x - t.x, o.y - t.y) < 0.8;
        split += near > 1;
        for (const perception::TrackOutput& o : r.tracks)
            tracked_at_seam += o.state == perception::TrackState::Confirmed &&
                               std::hypot(o.x - t.x, o.y - t.y) < 0.5;
    }
    CHECK(at_seam >= 4);  // the walk crosses the seam at least once in these 20 s
    CHECK(split == 0);
    CHECK(tracked_at_seam == at_seam);
    CHECK(ids.size() == 1);
}
