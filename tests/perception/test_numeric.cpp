// The shared numeric helpers (include/persontrack/numeric.h) give what the copies they replaced
// gave, so every result that uses them stays the same.
#include <catch2/catch.hpp>

#include "persontrack/numeric.h"
#include "persontrack/perception/scan_geometry.h"

// The constants the five copies spelled out.
static_assert(persontrack::kPi<float> == 3.14159265358979f);
static_assert(persontrack::kPi<double> == 3.14159265358979323846);

TEST_CASE("median is the middle sample, or the mean of the middle two", "[perception][numeric]") {
    using persontrack::median;
    CHECK(median({}) == 0);
    CHECK(median({4.0}) == 4.0);
    CHECK(median({3.0, 1.0, 2.0}) == 2.0);
    CHECK(median({4.0, 1.0, 3.0, 2.0}) == 2.5);  // unsorted input, even count
}

TEST_CASE("wrap_angle brings an angle into [-pi, pi]", "[perception][numeric]") {
    using persontrack::kPi;
    using persontrack::perception::wrap_angle;
    CHECK(wrap_angle(0.5f) == 0.5f);
    CHECK(wrap_angle(0.5f + 2 * kPi<float>) == Approx(0.5f).margin(1e-6));
    CHECK(wrap_angle(-0.5f - 4 * kPi<float>) == Approx(-0.5f).margin(1e-5));
    CHECK(wrap_angle(kPi<float>) == kPi<float>);  // the bound itself stays
}
