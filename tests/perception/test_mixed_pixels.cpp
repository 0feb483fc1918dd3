// The mixed-pixel filter (mixed_pixels.h) on the simulator's fitted Ouster model: the returns a
// straddling footprint puts inside a depth step's gap go, the surfaces stay; the pipeline then
// keeps a person walking where such points had entered the background model at start-up.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "persontrack/ouster/destagger.h"
#include "persontrack/perception/mixed_pixels.h"
#include "persontrack/perception/point_lut.h"
#include "persontrack/sim/simulator.h"
#include "support/paths.h"

using namespace persontrack;

namespace {

std::string office(const std::string& model) {
    return "name: mixed\nduration: 2\nsensor: {model: " + model +
           ", lidar_mode: 1024x10, profile: LEGACY, position: [0.6, 3.5], height: 1.3}\n"
           "room: {size: [12, 7], height: 2.8}\n"
           "objects:\n"
           "  - {name: desk, at: [3.0, 6.4], size: [1.6, 0.8, 0.75], material: wood}\n"
           "  - {name: lockers, at: [11.7, 1.4], size: [0.5, 1.8, 1.9], material: metal}\n"
           "  - {name: pillar, type: cylinder, at: [8.6, 5.0], radius: 0.25, height: 2.8, "
           "material: wall}\n"
           "  - {name: obstacle, at: [6.0, 3.5], size: [0.6, 1.3, 1.9], material: wood}\n"
           "persons:\n"
           "  - {id: 1, height: 1.75, start: [4.0, 2.0], heading: 0, script: [{stand: 2.0}]}\n"
           "  - {id: 2, height: 1.70, start: [7.5, 4.6], heading: 90, script: [{stand: 2.0}]}\n";
}

// Per scan: returns off their noise-free surface by more than 0.3 m (mixed pixels, by the
// simulator's own record of what each ray hit) and returns on it (within 0.1 m); how many of
// each the filter drops.
struct Tally {
    int mixed = 0, mixed_dropped = 0, surface = 0, surface_dropped = 0;
};

Tally tally(const std::string& model, int frames) {
    sim::Simulator sim(sim::parse_scenario(office(model)), 1);
    const auto lut = perception::make_point_lut(sim.info());
    const perception::MixedPixelParams params;  // the defaults
    sim::SimFrame frame;
    perception::ScanPoints scan, kept;
    Tally t;
    for (int i = 0; i < frames; ++i) {
        sim.frame(i, frame);
        perception::make_scan_points(frame.scan, lut, scan);
        perception::drop_mixed_pixels(scan, params, kept);
        std::vector<float> hit_range(frame.owner.size(), 0.f);  // noise-free, staggered
        for (size_t p = 0; p < hit_range.size(); ++p) {
            const float* q = &frame.hit_xyz[3 * p];
            hit_range[p] = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
        }
        const auto hit = ouster::destaggered(hit_range, frame.scan.h, frame.scan.w,
                                             sim.info().pixel_shift_by_row);
        for (size_t p = 0; p < scan.range_m.size(); ++p) {
            const float r = scan.range_m[p], truth = hit[p];
            if (r <= 0) continue;
            const bool dropped = kept.range_m[p] == 0.f;
            if (truth > 0 && std::fabs(r - truth) > 0.3f) {
                ++t.mixed;
                t.mixed_dropped += dropped;
            } else if (truth > 0 && std::fabs(r - truth) < 0.1f) {
                ++t.surface;
                t.surface_dropped += dropped;
            }
        }
    }
    return t;
}

}  // namespace

TEST_CASE("mixed pixels: the fitted Ouster model's gap returns are dropped, surfaces kept",
          "[perception][sim]") {
    // An office with two persons, a pillar and a partition in front of walls metres behind: on
    // the `ouster` model some edge returns lie inside the gap. The filter drops most of them and
    // almost no return that lies on its surface. Without the filter (or with the row test
    // broken) mixed_dropped is 0 and the first check fails; a test that also cut grazing walls or
    // the floor would fail the last.
    const Tally t = tally("ouster", 10);
    INFO("mixed " << t.mixed << " dropped " << t.mixed_dropped << "; surface " << t.surface
                  << " dropped " << t.surface_dropped);
    REQUIRE(t.mixed >= 200);
    CHECK(t.mixed_dropped >= 0.2 * t.mixed);  // 29 % measured: the rest straddle rows or pairs
    CHECK(t.surface_dropped <= 0.002 * t.surface);
}

TEST_CASE("mixed pixels: a scan without them (the ideal model) loses almost nothing",
          "[perception][sim]") {
    // The `ideal` model has sharp edges: every return lies on its surface, and the filter drops
    // almost none (a one-column sliver between two others would be the only loss).
    const Tally t = tally("ideal", 5);
    INFO("surface " << t.surface << " dropped " << t.surface_dropped);
    CHECK(t.mixed == 0);
    REQUIRE(t.surface > 50000);
    CHECK(t.surface_dropped <= 0.001 * t.surface);
}
