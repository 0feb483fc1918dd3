// Ray-primitive intersection against distances worked out by hand, and the body model's
// proportions.
#include <catch2/catch.hpp>

#include "persontrack/sim/body.h"
#include "persontrack/sim/geometry.h"

using namespace persontrack::sim;
using persontrack::kPi;

TEST_CASE("analytic intersections hit where they should", "[sim][geometry]") {
    double t;
    V3 n;
    const V3 o{0, 0, 0}, x{1, 0, 0};
    // Box 1 m ahead, 0.5 half size: entry face at x = 2.5.
    auto box = make_box({3, 0, 0}, {0.5, 0.5, 0.5}, Frame3::Identity(), 0, 0);
    REQUIRE(intersect(box, o, x, 0, 100, t, n));
    CHECK(t == Approx(2.5));
    CHECK(n.x() == Approx(-1));
    CHECK_FALSE(intersect(box, o, normalized({1, 1, 0}), 0, 100, t, n));
    CHECK_FALSE(intersect(box, o, x, 0, 2.0, t, n));  // beyond t_max
    // Rotated 45 degrees: the corner comes forward to 3 - 0.5*sqrt(2).
    auto rbox = make_box({3, 0, 0}, {0.5, 0.5, 0.5}, yaw_frame(kPi<double> / 4), 0, 0);
    REQUIRE(intersect(rbox, o, x, 0, 100, t, n));
    CHECK(t == Approx(3 - 0.5 * std::sqrt(2.0)));
    // Sphere-shaped ellipsoid radius 1 at 5 m; stretched ellipsoid radius 2 along x.
    auto sph = make_ellipsoid({5, 0, 0}, {1, 1, 1}, Frame3::Identity(), 0, 0);
    REQUIRE(intersect(sph, o, x, 0, 100, t, n));
    CHECK(t == Approx(4));
    auto ell = make_ellipsoid({5, 0, 0}, {2, 0.5, 0.5}, Frame3::Identity(), 0, 0);
    REQUIRE(intersect(ell, o, x, 0, 100, t, n));
    CHECK(t == Approx(3));
    // Vertical capsule at x = 4, radius 0.2: the side at 3.8; above it, the end cap.
    auto cap = make_capsule({4, 0, -1}, {4, 0, 1}, 0.2, 0, 0);
    REQUIRE(intersect(cap, o, x, 0, 100, t, n));
    CHECK(t == Approx(3.8));
    REQUIRE(intersect(cap, {4, 0, 5}, {0, 0, -1}, 0, 100, t, n));
    CHECK(t == Approx(3.8));  // 5 - (1 + 0.2)
    CHECK(n.z() == Approx(1));
    // Cylinder radius 0.3 from z = 0 to 2 at x = 2: side at 1.7; from above, the top cap.
    auto cyl = make_cylinder({2, 0, 0}, 0.3, 2.0, 0, 0);
    REQUIRE(intersect(cyl, {0, 0, 1}, x, 0, 100, t, n));
    CHECK(t == Approx(1.7));
    REQUIRE(intersect(cyl, {2, 0, 3}, {0, 0, -1}, 0, 100, t, n));
    CHECK(t == Approx(1.0));
    CHECK_FALSE(intersect(cyl, {0, 0, 2.5}, x, 0, 100, t, n));  // passes above
}

TEST_CASE("a standing person has human proportions", "[sim][geometry]") {
    for (double height : {1.5, 1.75, 2.0}) {
        PersonSpec spec;
        spec.height = height;
        BodyState st;
        st.present = true;
        st.joints.shoulder_abd[0] = st.joints.shoulder_abd[1] = 0.07;
        std::vector<Primitive> prims;
        const TruthBox b = add_person(spec, st, MaterialIds{}, nullptr, 0, 1, prims);
        CHECK(prims.size() >= 14);  // legs, feet, pelvis, torso, shoulders, neck, head, arms
        CHECK(b.height == Approx(height).epsilon(0.03));
        CHECK(b.centre.z() == Approx(height / 2).epsilon(0.05));
        CHECK(b.width > 0.24 * height);  // shoulders and arms
        CHECK(b.width < 0.36 * height);
        CHECK(b.length < 0.2 * height);
    }
}
