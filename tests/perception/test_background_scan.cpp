// Background subtraction's per-scan pixel passes (background_scan.h) against the loops they
// replaced (tests/support/previous_background_scan.h): the same moving pixels in the same order,
// the same see-through counts and the same static counters and previous ranges to the bit, on
// random scans made to hit every branch (no return, negative, NaN and signed-zero ranges, exact
// ties with interval ends, the margin and the tolerance, empty and overlapping intervals,
// counters at 255, counts wrapping at 65535) and lengths that are no multiple of the lanes.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "persontrack/perception/background_scan.h"
#include "support/previous_background_scan.h"

using namespace persontrack::perception;

namespace {

// Ranges on a 1/64 m grid (so that sums and differences tie with interval ends, margins and
// tolerances exactly), or the special values.
float random_range(std::mt19937& rng, float centre) {
    std::uniform_int_distribution<int> kind(0, 99), q(-16, 16);
    const int k = kind(rng);
    if (k < 8) return 0.f;
    if (k < 9) return -0.f;
    if (k < 11) return -1.f;
    if (k < 12) return std::numeric_limits<float>::quiet_NaN();
    if (k < 13) return std::numeric_limits<float>::infinity();
    if (k < 55) return centre;
    return centre + float(q(rng)) / 64.f;
}

RangeSlot random_slot(std::mt19937& rng, float centre) {
    std::uniform_int_distribution<int> kind(0, 9), q(-12, 12);
    RangeSlot s;  // both intervals empty (lo 1 > hi 0)
    const int k = kind(rng);
    if (k == 0) return s;
    auto at = [&](int d) { return centre + float(d) / 64.f; };
    s.lo[0] = at(q(rng));
    s.hi[0] = k == 1 ? s.lo[0] : at(q(rng));  // a point interval, or empty when reversed
    if (k >= 6) {
        s.lo[1] = at(q(rng));
        s.hi[1] = at(q(rng));
    }
    if (k == 9) s.hi[1] = std::numeric_limits<float>::quiet_NaN();
    return s;
}

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
    // An empty vector's data() may be null, which memcmp must not get (UBSan).
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
}

const size_t kLengths[] = {0, 3, 17, 4099, 65541};

}  // namespace

TEST_CASE("background scan: the moving pixels are the previous loop's",
          "[perception][background]") {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> centre(0.f, 30.f);
    for (const size_t n : kLengths) {
        for (const float min_range : {0.f, 0.5f, 1.f}) {
            INFO("n " << n << ", min_range " << min_range);
            std::vector<float> range(n);
            std::vector<RangeSlot> slots(n);
            for (size_t i = 0; i < n; ++i) {
                const float c = std::round(centre(rng) * 64.f) / 64.f;
                range[i] = random_range(rng, c);
                slots[i] = random_slot(rng, c);
            }
            // Flags already set stay set (the ROIs set theirs after, on the same flags).
            std::vector<uint8_t> flags_now(n, 0);
            for (size_t i = 0; i < n; i += 7) flags_now[i] = 1;
            std::vector<uint8_t> flags_before = flags_now;
            std::vector<int> now = {-5}, before = {-5};  // appended to
            find_moving_pixels(range.data(), slots.data(), n, min_range, flags_now.data(), now);
            pt_previous::find_moving_pixels(range.data(), slots.data(), n, min_range,
                                            flags_before.data(), before);
            REQUIRE(now == before);
            REQUIRE(flags_now == flags_before);
            if (n > 1000) CHECK(before.size() > n / 10);  // not a test of nothing moving
        }
    }
}

TEST_CASE("background scan: the see-through counts are the previous loop's",
          "[perception][background]") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> centre(0.f, 30.f);
    for (const size_t n : kLengths) {
        for (const float margin : {0.f, 0.25f, 0.5f}) {
            for (const int voxels : {1, 37, 5000}) {
                INFO("n " << n << ", margin " << margin << ", voxels " << voxels);
                std::uniform_int_distribution<int> owner_of(-1, voxels - 1);
                std::vector<float> range(n), owner_range(n, 0.f);
                std::vector<int32_t> owner(n);
                int v = 0;
                for (size_t i = 0; i < n; ++i) {
                    const float c = std::round(centre(rng) * 64.f) / 64.f;
                    // Runs of one owner, as voxels' pixels lie; one voxel owns all at 1.
                    if (i % 9 == 0) v = owner_of(rng);
                    owner[i] = v;
                    owner_range[i] = v < 0 ? 0.f : c;
                    range[i] = random_range(rng, c);
                }
                std::vector<uint16_t> now(size_t(voxels), 0), before(size_t(voxels), 0);
                std::vector<uint16_t> seen(size_t(voxels), 0);
                // Counts start anywhere (wrapping at 65535 is the counter type's, as before).
                for (size_t k = 0; k < now.size(); ++k) now[k] = before[k] = uint16_t(65530 + k);
                count_see_through(range.data(), owner.data(), owner_range.data(), n, margin,
                                  now.data());
                pt_previous::count_see_through(range.data(), owner.data(), owner_range.data(), n,
                                               margin, before.data(), seen.data());
                REQUIRE(now == before);
            }
        }
    }
}

TEST_CASE("background scan: the static counters are the previous loop's",
          "[perception][background]") {
    std::mt19937 rng(23);
    std::uniform_real_distribution<float> centre(0.f, 30.f);
    std::uniform_int_distribution<int> counter(0, 255), flag(0, 3);
    for (const size_t n : kLengths) {
        for (const float tol : {0.f, 0.05f, 0.125f}) {
            INFO("n " << n << ", tol " << tol);
            std::vector<float> centres(n), range(n), prev_now(n);
            std::vector<uint8_t> moving(n), now(n);
            for (size_t i = 0; i < n; ++i) {
                centres[i] = std::round(centre(rng) * 64.f) / 64.f;
                prev_now[i] = random_range(rng, centres[i]);
                const int c = counter(rng);
                now[i] = uint8_t(i % 4 == 0 ? 255 - int(i % 3) : c);  // near saturation too
            }
            std::vector<float> prev_before = prev_now;
            std::vector<uint8_t> before = now;
            for (int scan = 0; scan < 6; ++scan) {
                for (size_t i = 0; i < n; ++i) {
                    range[i] = random_range(rng, centres[i]);
                    const int f = flag(rng);
                    moving[i] = uint8_t(f == 0 ? 0 : f == 1 ? 1 : f == 2 ? 255 : 2);
                }
                count_static_scans(range.data(), moving.data(), n, tol, prev_now.data(),
                                   now.data());
                pt_previous::count_static(range.data(), moving.data(), n, tol, prev_before.data(),
                                          before.data());
                REQUIRE(now == before);
                REQUIRE(same_bits(prev_now, prev_before));
            }
        }
    }
}
