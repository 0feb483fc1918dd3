// View motion's comparison kernel (view_compare.h) against the pixel-by-pixel loop it replaced
// (tests/support/previous_view_compare.h): the same counts and, after every scan, the same
// reference view, previous scan and steady counters to the bit, on the SDK's capture of a
// moving sensor and on random sequences made to hit every branch (no return, NaN, exact ties
// of the tolerance, counters wrapping at 65535, absorbing at once or never, moving or not).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "persontrack/io/pcap_scans.h"
#include "persontrack/ouster/metadata.h"
#include "persontrack/perception/point_lut.h"
#include "persontrack/perception/scan_points.h"
#include "persontrack/perception/view_compare.h"
#include "support/paths.h"
#include "support/previous_view_compare.h"

using namespace persontrack;
using namespace persontrack::perception;

namespace {

struct State {  // one ViewMotion's per-pixel arrays
    std::vector<float> ref, prev;
    std::vector<uint16_t> steady;
};

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
    // An empty vector's data() may be null, which memcmp must not get (UBSan).
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
}

// Both kernels on the same scan from the same state; requires the same counts and arrays.
void check_same(const std::vector<float>& range, State& now, State& before,
                const ViewCompareParams& p) {
    const size_t n = range.size();
    const ViewCompareCounts a =
        compare_views(range.data(), now.ref.data(), now.prev.data(), now.steady.data(), n, p);
    const ViewCompareCounts b = pt_previous::compare_views(
        range.data(), before.ref.data(), before.prev.data(), before.steady.data(), n, p);
    REQUIRE(a.vs_ref == b.vs_ref);
    REQUIRE(a.n_ref == b.n_ref);
    REQUIRE(a.vs_prev == b.vs_prev);
    REQUIRE(a.n_prev == b.n_prev);
    REQUIRE(same_bits(now.ref, before.ref));
    REQUIRE(same_bits(now.prev, before.prev));
    REQUIRE(now.steady == before.steady);
}

// A range quantised to 1/64 m (so that differences hit the tolerance exactly), or no return,
// a negative or a NaN range.
float random_range(std::mt19937& rng, float centre) {
    std::uniform_int_distribution<int> kind(0, 99), q(-16, 16);
    const int k = kind(rng);
    if (k < 8) return 0.f;
    if (k < 10) return -1.f;
    if (k < 11) return std::numeric_limits<float>::quiet_NaN();
    if (k < 60) return centre;             // steady
    return centre + float(q(rng)) / 64.f;  // steps of up to 0.25 m
}

}  // namespace

TEST_CASE("view compare: the lanes decide as the previous loop on random sequences",
          "[perception][view_motion]") {
    std::mt19937 rng(17);
    std::uniform_real_distribution<float> centre(0.3f, 30.f);
    std::uniform_int_distribution<int> count(0, 65535);
    const size_t n = 4099;  // not a multiple of four: the tail is done one by one
    for (const int absorb : {0, 1, 3, 50, 70000}) {
        for (const float rel : {0.02f, 0.f}) {
            INFO("absorb_scans " << absorb << ", tolerance_rel " << rel);
            ViewCompareParams p;
            p.absorb_scans = absorb;
            p.tolerance_rel = rel;
            p.tolerance_m = rel > 0 ? 0.10f : 0.125f;  // 0.125: exact ties at 1/64 m steps
            std::vector<float> centres(n);
            for (float& c : centres) c = std::round(centre(rng) * 64.f) / 64.f;
            State now;
            for (size_t i = 0; i < n; ++i) {
                now.ref.push_back(random_range(rng, centres[i]));
                now.prev.push_back(random_range(rng, centres[i]));
                // Counters near the wrap and near the absorb count, as well as anywhere.
                const int c = i % 3 == 0 ? 65535 - int(i % 5) : i % 3 == 1 ? count(rng) : 0;
                now.steady.push_back(uint16_t(c));
            }
            State before = now;
            std::vector<float> range(n);
            for (int scan = 0; scan < 40; ++scan) {
                p.moving = scan % 7 == 3;
                for (size_t i = 0; i < n; ++i) range[i] = random_range(rng, centres[i]);
                check_same(range, now, before, p);
            }
        }
    }
}

TEST_CASE("view compare: the lanes decide as the previous loop on a moving sensor's capture",
          "[perception][view_motion][real]") {
    // The SDK's OS-1-128 capture of a moving sensor: most pixels change scan to scan.
    PT_REQUIRE_SAMPLES();
    const auto dir = pt_test::samples_dir() / "sdk-tests";
    const auto info = ouster::load_metadata((dir / "OS-1-128_v2.3.0_1024x10.json").string());
    const auto lut = make_point_lut(info);
    std::vector<std::vector<float>> scans;
    ScanPoints points;
    io::CaptureCallbacks cb;
    cb.on_scan = [&](const ouster::LidarScan& scan) {
        make_scan_points(scan, lut, points);
        scans.push_back(points.range_m);
        return true;
    };
    io::decode_capture((dir / "OS-1-128_v2.3.0_1024x10_lb_n3.pcap").string(), info, cb);
    REQUIRE(scans.size() == 3);
    for (const bool moving : {false, true}) {
        ViewCompareParams p;
        p.absorb_scans = 2;  // pixels join the reference within the capture
        p.moving = moving;
        State now{scans[0], scans[0], std::vector<uint16_t>(scans[0].size(), 0)};
        State before = now;
        for (int k = 0; k < 4; ++k) check_same(scans[size_t(1 + k % 2)], now, before, p);
        if (!moving) CHECK(!same_bits(now.ref, scans[0]));  // some pixels were absorbed
    }
}
