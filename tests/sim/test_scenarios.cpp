// Each scenario of tools/scenarios/ produces the truth it is meant to: who is visible when,
// what the occluder hides, how the near sensor crops, poses and movers. Frames are sampled
// (every k-th) to keep the suite quick.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <map>
#include <set>

#include "persontrack/sim/simulator.h"
#include "sim_support.h"

using namespace persontrack;

namespace {

struct Run {
    std::vector<sim::FrameTruth> truth;  // sampled frames, in order
    int step = 1;
    double period = 0.1;
};

Run simulate(const std::string& name, int step,
             const std::function<void(const sim::SimFrame&)>& each = {}) {
    sim::Simulator s(pt_test::scenario(name), 1);
    Run run;
    run.step = step;
    run.period = s.frame_period_s();
    sim::SimFrame f;
    for (int i = 0; i < s.frame_count(); i += step) {
        s.frame(i, f);
        if (each) each(f);
        run.truth.push_back(f.truth);
    }
    return run;
}

const sim::ObjectTruth* find(const std::vector<sim::ObjectTruth>& list, int id) {
    for (const auto& o : list)
        if (o.id == id) return &o;
    return nullptr;
}

// Longest run of consecutive sampled frames in which person id is present but not visible.
double longest_hidden_s(const Run& run, int id) {
    int best = 0, cur = 0;
    for (const auto& t : run.truth) {
        const auto* p = find(t.persons, id);
        cur = (p && !p->visible) ? cur + 1 : 0;
        best = std::max(best, cur);
    }
    return best * run.step * run.period;
}

double visible_share(const Run& run, int id) {
    int n = 0, v = 0;
    for (const auto& t : run.truth)
        if (const auto* p = find(t.persons, id)) {
            ++n;
            v += p->visible;
        }
    return n ? double(v) / n : 0.0;
}

}  // namespace

TEST_CASE("baseline: visible from the start, out of view ~7 s, back again", "[sim][scenario]") {
    const Run run = simulate("baseline", 5);
    REQUIRE(run.truth.front().persons.size() == 1);
    CHECK(run.truth.front().persons[0].visible);
    CHECK(run.truth.back().persons[0].visible);  // returned
    const double hidden = longest_hidden_s(run, 1);
    CHECK(hidden >= 5.0);
    CHECK(hidden <= 9.0);
    CHECK(visible_share(run, 1) > 0.75);
    for (const auto& t : run.truth) {
        const auto& p = t.persons[0];
        CHECK(p.height > 1.6);  // a 1.78 m person walking
        CHECK(p.height < 1.85);
        // Points fall off with distance: at 2-3 m a person has hundreds of returns.
        if (std::hypot(p.x, p.y) < 3.0) CHECK(p.points > 200);
    }
    // Walking at 1.2 m/s: about 0.6 m between samples 0.5 s apart on a straight leg.
    const auto& a = run.truth[1].persons[0];
    const auto& b = run.truth[2].persons[0];
    CHECK(std::hypot(b.x - a.x, b.y - a.y) == Approx(0.6).margin(0.08));
}

TEST_CASE("baseline at 1024x20 and 2048x10 keep the scene, change the sampling",
          "[sim][scenario]") {
    sim::Simulator base(pt_test::scenario("baseline"), 1);
    sim::Simulator fast(pt_test::scenario("baseline-1024x20"), 1);
    sim::Simulator fine(pt_test::scenario("baseline-2048x10"), 1);
    CHECK(fast.frame_count() == 2 * base.frame_count());
    CHECK(fine.info().columns_per_frame == 2048);
    CHECK(fine.info().udp_profile_lidar == ouster::LidarProfile::RNG19_RFL8_SIG16_NIR16);
    sim::SimFrame fb, ff, fn;
    base.frame(10, fb);
    fast.frame(20, ff);  // same moment at 20 Hz
    fine.frame(10, fn);
    CHECK(ff.truth.sensor_time_ns == fb.truth.sensor_time_ns);
    const auto& pb = fb.truth.persons.at(0);
    const auto& pf = ff.truth.persons.at(0);
    const auto& pn = fn.truth.persons.at(0);
    CHECK(std::hypot(pf.x - pb.x, pf.y - pb.y) < 0.05);
    // Twice the columns, about twice the returns on the person.
    CHECK(double(pn.points) / pb.points == Approx(2.0).margin(0.3));
    CHECK(double(pf.points) / pb.points == Approx(1.0).margin(0.2));
}

TEST_CASE("poses: crouch, jumping jacks, stretches, pick/carry/place, jump, sit",
          "[sim][scenario]") {
    const Run run = simulate("poses", 2);
    std::map<std::string, std::vector<sim::ObjectTruth>> by_pose;
    for (const auto& t : run.truth) {
        REQUIRE(t.persons.size() == 1);
        by_pose[t.persons[0].pose].push_back(t.persons[0]);
    }
    for (const char* pose : {"walk", "stand", "crouch", "jumping_jacks", "stretch", "pick", "carry",
                             "place", "jump", "sit"})
        CHECK(by_pose.count(pose) == 1);
    auto max_of = [&](const char* pose, double sim::ObjectTruth::*f) {
        double v = 0;
        for (const auto& o : by_pose[pose]) v = std::max(v, o.*f);
        return v;
    };
    auto min_of = [&](const char* pose, double sim::ObjectTruth::*f) {
        double v = 1e9;
        for (const auto& o : by_pose[pose]) v = std::min(v, o.*f);
        return v;
    };
    const double standing = max_of("stand", &sim::ObjectTruth::height);
    CHECK(standing == Approx(1.72).margin(0.06));
    CHECK(min_of("crouch", &sim::ObjectTruth::height) < 0.75 * standing);
    CHECK(min_of("sit", &sim::ObjectTruth::height) < 0.8 * standing);
    CHECK(max_of("stretch", &sim::ObjectTruth::height) > standing + 0.25);  // arms up
    CHECK(max_of("stretch", &sim::ObjectTruth::width) > 1.4);               // arms out
    CHECK(max_of("jumping_jacks", &sim::ObjectTruth::width) > 0.9);
    CHECK(max_of("jump", &sim::ObjectTruth::z) > min_of("stand", &sim::ObjectTruth::z) + 0.1);
    CHECK(min_of("carry", &sim::ObjectTruth::length) > 0.5);  // the box sticks out in front
    for (const auto& [pose, list] : by_pose)
        for (const auto& o : list) CHECK(o.visible);  // mid-room, always in view
}

TEST_CASE("occlusion: the person disappears behind the obstacle, not elsewhere",
          "[sim][scenario]") {
    const Run run = simulate("occlusion", 2);
    int behind = 0, hidden_behind = 0, beside = 0, visible_beside = 0;
    for (const auto& t : run.truth) {
        const auto& p = t.persons.at(0);
        // Obstacle: 5.1-5.7 m ahead, 1.3 m wide; its shadow at the person's 6.9 m is
        // |y| < ~0.8 m. Fully inside: |y| < 0.45; clearly outside: |y| > 1.3.
        if (p.x > 6.3 && std::abs(p.y) < 0.45) {
            ++behind;
            hidden_behind += !p.visible;
        }
        if (p.x > 6.3 && std::abs(p.y) > 1.3) {
            ++beside;
            visible_beside += p.visible;
        }
    }
    REQUIRE(behind >= 8);  // walked behind it several times and stood there
    REQUIRE(beside >= 8);
    CHECK(hidden_behind == behind);
    CHECK(visible_beside == beside);
    CHECK(longest_hidden_s(run, 1) >= 3.0);  // the stand behind the obstacle
}

TEST_CASE("two-persons: both leave once for > 2 s and occlude each other", "[sim][scenario]") {
    const Run run = simulate("two-persons", 2);
    for (int id : {1, 2}) {
        INFO("person " << id);
        CHECK(run.truth.front().persons.size() == 2);
        CHECK(find(run.truth.front().persons, id)->visible);
        CHECK(longest_hidden_s(run, id) > 2.0);
        CHECK(find(run.truth.back().persons, id)->visible);
    }
    // Some frame where both are in the room on nearly the same bearing, and the farther one
    // loses most of its returns to the nearer one.
    bool occluded = false;
    for (const auto& t : run.truth) {
        const auto* a = find(t.persons, 1);
        const auto* b = find(t.persons, 2);
        if (!a || !b) continue;
        const double ra = std::hypot(a->x, a->y), rb = std::hypot(b->x, b->y);
        const double d =
            std::abs(std::remainder(std::atan2(a->y, a->x) - std::atan2(b->y, b->x), 2 * M_PI));
        const auto* far = ra > rb ? a : b;
        if (d < 0.02 && std::abs(ra - rb) > 1.0 && std::abs(far->y) < 3.4)
            occluded |= far->points < 20;
    }
    CHECK(occluded);
}

TEST_CASE("standing-start: still for 5 s, then walking", "[sim][scenario]") {
    const Run run = simulate("standing-start", 5);
    const auto& p0 = run.truth.front().persons.at(0);
    CHECK(p0.visible);
    for (const auto& t : run.truth) {
        const auto& p = t.persons.at(0);
        if (t.index < 50) {
            CHECK(std::hypot(p.x - p0.x, p.y - p0.y) < 0.01);
            CHECK(p.pose == "stand");
            CHECK(p.visible);
        }
        if (t.index >= 80 && t.index <= 120) CHECK(std::hypot(p.x - p0.x, p.y - p0.y) > 1.0);
    }
}

TEST_CASE("near-sensor: passing within 1.5 m, the person is cropped but seen", "[sim][scenario]") {
    int near = 0, cropped = 0;
    uint32_t min_range = 1u << 30;
    simulate("near-sensor", 3, [&](const sim::SimFrame& f) {
        for (uint32_t r : f.scan.range)
            if (r) min_range = std::min(min_range, r);
        const auto& p = f.truth.persons.at(0);
        const double d = std::hypot(p.x, p.y);
        if (d > 1.5) return;
        ++near;
        CHECK(d > 0.8);
        CHECK(p.visible);
        // Vertical extent of the returns on the person vs its true height.
        double lo = 1e9, hi = -1e9;
        for (size_t i = 0; i < f.owner.size(); ++i)
            if (f.owner[i] == 1) {
                lo = std::min(lo, double(f.hit_xyz[3 * i + 2]));
                hi = std::max(hi, double(f.hit_xyz[3 * i + 2]));
            }
        cropped += (hi - lo) < 0.6 * p.height;
    });
    CHECK(near >= 10);
    CHECK(cropped == near);
    CHECK(min_range >= 800 - 60);  // no return under 0.8 m (noise aside)
}

TEST_CASE("crowd: eight people, pairs walking side by side", "[sim][scenario]") {
    const Run run = simulate("crowd", 10);
    int visible_total = 0;
    for (const auto& t : run.truth) {
        REQUIRE(t.persons.size() == 8);
        for (const auto& p : t.persons) visible_total += p.visible;
    }
    CHECK(visible_total > int(run.truth.size()) * 8 * 0.7);
    std::set<double> heights;
    for (const auto& p : run.truth.front().persons) heights.insert(p.height);
    CHECK(*heights.begin() < 1.62);
    CHECK(*heights.rbegin() > 1.8);
    const auto& t = run.truth[1];
    const auto* a = find(t.persons, 1);
    const auto* b = find(t.persons, 2);
    CHECK(std::hypot(a->x - b->x, a->y - b->y) == Approx(0.6).margin(0.15));
}

TEST_CASE("empty: nobody, a door swinging", "[sim][scenario]") {
    const Run run = simulate("empty", 5);
    double lo = 1e9, hi = -1e9;
    for (const auto& t : run.truth) {
        CHECK(t.persons.empty());
        REQUIRE(t.movers.size() == 1);
        CHECK(t.movers[0].kind == "door");
        CHECK(t.movers[0].visible);
        lo = std::min(lo, t.movers[0].heading);
        hi = std::max(hi, t.movers[0].heading);
    }
    CHECK(hi - lo > 1.2);  // swings through most of its 80 degrees
}

TEST_CASE("non-person: a cart and a chair alone, then a person", "[sim][scenario]") {
    const Run run = simulate("non-person", 5);
    bool cart_moved_alone = false, person_later = false;
    double x0 = run.truth.front().movers.at(0).x;
    for (const auto& t : run.truth) {
        const auto& cart = t.movers.at(0);
        CHECK(cart.kind == "cart");
        if (t.index < 200) {
            CHECK(t.persons.empty());
            cart_moved_alone |= cart.visible && std::abs(cart.x - x0) > 3.0;
        } else if (t.index > 260) {
            person_later |= !t.persons.empty() && t.persons[0].visible;
        }
    }
    CHECK(cart_moved_alone);
    CHECK(person_later);
    // The office chair rolls out from its desk between 9 s and 12 s.
    const auto& chair0 = run.truth.front().movers.at(1);
    const auto& chair1 = run.truth.back().movers.at(1);
    CHECK(chair0.kind == "chair");
    CHECK(chair0.pose == "still");
    CHECK(chair0.visible);
    CHECK(std::hypot(chair1.x - chair0.x, chair1.y - chair0.y) > 1.0);
}
