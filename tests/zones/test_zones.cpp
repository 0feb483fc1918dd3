// The zone engine on scripted walks: enter/exit with dwell, hysteresis on edges, line crossings
// by direction, births and losses, exclude zones, and the zones file's checks.
#include <catch2/catch.hpp>
#include <cmath>

#include "persontrack/zones/engine.h"
#include "persontrack/zones/geometry.h"
#include "persontrack/zones/site.h"
#include "persontrack/zones/zones.h"

namespace pz = persontrack::zones;

namespace {

const char* kZones = R"(
hysteresis_m: 0.3
zones:
  - name: room
    kind: count
    polygon: [[0, 0], [4, 0], [4, 3], [0, 3]]
  - name: door
    kind: line
    line: [[6, -1], [6, 4]]
  - name: mirror
    kind: exclude
    polygon: [[10, 0], [11, 0], [11, 1], [10, 1]]
)";

struct Run {
    pz::ZoneSet set = pz::parse_zones(kZones, "test.yaml");
    pz::ZoneState state = pz::make_state(set);
    double t = 0;
    std::vector<pz::ZoneEvent> events;
    // One frame at 10 Hz with these tracks.
    void frame(const std::vector<pz::TrackPoint>& tracks) {
        t += 0.1;
        for (auto& e : pz::update(set, state, t, tracks)) events.push_back(e);
    }
    // Track `id` walks from a to b in `steps` frames.
    void walk(int64_t id, pz::Point2 a, pz::Point2 b, int steps) {
        for (int i = 0; i <= steps; ++i) {
            const double f = double(i) / steps;
            frame({{id, a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), 1.0, true}});
        }
    }
    int count(const std::string& event, const std::string& how = "crossed") const {
        int n = 0;
        for (const auto& e : events) n += e.event == event && e.how == how;
        return n;
    }
};

}  // namespace

TEST_CASE("zones: signed distances and crossings", "[zones]") {
    const std::vector<pz::Point2> square{{0, 0}, {4, 0}, {4, 3}, {0, 3}};
    CHECK(pz::polygon_signed_distance(square, {2, 1}) == Approx(1.0));
    CHECK(pz::polygon_signed_distance(square, {-0.5, 1}) == Approx(-0.5));
    const std::vector<pz::Point2> line{{0, 0}, {0, 5}};  // walking north: left is -x
    CHECK(pz::polyline_signed_distance(line, {-1, 2}) == Approx(1.0));
    CHECK(pz::polyline_signed_distance(line, {2, 2}) == Approx(-2.0));
    CHECK(pz::crosses_polyline(line, {-1, 2}, {1, 2}));
    CHECK_FALSE(pz::crosses_polyline(line, {-1, 6}, {1, 6}));  // past its end
}

TEST_CASE("zones: a walk in and out is one entry and one exit with its dwell", "[zones]") {
    Run r;
    r.walk(1, {-2, 1.5}, {2, 1.5}, 40);  // in, 2 m deep
    CHECK(pz::occupancy(r.state, 0) == 1);
    for (int i = 0; i < 30; ++i) r.frame({{1, 2, 1.5, 1.0, true}});  // 3 s inside
    r.walk(1, {2, 1.5}, {-2, 1.5}, 40);
    CHECK(r.count("enter") == 1);
    CHECK(r.count("exit") == 1);
    CHECK(pz::occupancy(r.state, 0) == 0);
    CHECK(r.state.total[0].entries == 1);
    CHECK(r.state.total[0].exits == 1);
    // Entered at the first frame 0.15 m inside (x=0.2, t=2.3 s), left at the first 0.15 m
    // outside on the way back (x=-0.2, t=9.4 s).
    REQUIRE(r.state.total[0].visits == 1);
    CHECK(r.state.total[0].dwell_sum_s == Approx(7.1));
}

TEST_CASE("zones: wandering on an edge within the hysteresis counts once", "[zones]") {
    // Proves the hysteresis: +-0.14 m about the edge (less than half the 0.3 m band) for 20 s
    // after one clear entry gives no further event; +-0.2 m gives one entry per real pass.
    Run r;
    r.walk(1, {-1, 1.5}, {0.5, 1.5}, 15);
    for (int i = 0; i < 200; ++i) r.frame({{1, (i % 2 ? 0.14 : -0.14), 1.5, 1.0, true}});
    CHECK(r.count("enter") == 1);
    CHECK(r.count("exit") == 0);
    Run wide;
    wide.walk(1, {-1, 1.5}, {0.5, 1.5}, 15);
    for (int i = 0; i < 10; ++i) wide.frame({{1, (i % 2 ? 0.2 : -0.2), 1.5, 1.0, true}});
    CHECK(wide.count("enter") == 6);  // the first, then each of the 5 swings back in
    CHECK(wide.count("exit") == 5);
}

TEST_CASE("zones: a line counts crossings by direction, not walks around its end", "[zones]") {
    Run r;
    r.walk(1, {7, 1}, {5, 1}, 20);  // right of the north-going line to its left: in
    r.walk(1, {5, 1}, {7, 1}, 20);  // back: out
    CHECK(r.count("in") == 1);
    CHECK(r.count("out") == 1);
    CHECK(r.state.total[1].entries == 1);
    CHECK(r.state.total[1].exits == 1);
    Run around;
    around.walk(2, {7, 3}, {7, 5}, 20);  // past the end at y=4 ...
    around.walk(2, {7, 5}, {5, 5}, 20);
    around.walk(2, {5, 5}, {5, 3}, 20);  // ... and down on the other side
    CHECK(around.count("in") == 0);
    CHECK(around.count("out") == 0);
    Run jitter;  // standing on the line, swaying 0.1 m
    jitter.walk(3, {7, 1}, {6.1, 1}, 10);
    for (int i = 0; i < 100; ++i) jitter.frame({{3, (i % 2 ? 6.1 : 5.9), 1, 1.0, true}});
    CHECK(jitter.count("in") + jitter.count("out") == 0);
}

TEST_CASE("zones: a track born or lost inside is no entry or exit, occupancy is right", "[zones]") {
    Run r;
    r.frame({{5, 2, 1.5, 1.0, true}});  // first seen inside
    CHECK(r.count("enter", "born") == 1);
    CHECK(r.count("enter") == 0);
    CHECK(pz::occupancy(r.state, 0) == 1);
    r.frame({{5, 2, 1.5, 1.0, false}});  // coasting: still inside
    CHECK(pz::occupancy(r.state, 0) == 1);
    r.frame({});  // the track ended
    CHECK(r.count("exit", "lost") == 1);
    CHECK(r.count("exit") == 0);
    CHECK(pz::occupancy(r.state, 0) == 0);
    CHECK(r.state.total[0].entries == 0);
    CHECK(r.state.total[0].exits == 0);
}

// The tracker's re-identification gives a person found again (within pipeline.tracker.revive_s)
// the id of the track it lost: a crossing made while the id was gone is counted when it comes
// back on the other side; an id found again on the same side counts nothing; after
// kRememberEndedS the old id's place is forgotten (a new person).
TEST_CASE("zones: a crossing while the track was lost counts when its id comes back", "[zones]") {
    Run line;
    line.walk(1, {8, 1}, {7, 1}, 5);              // right of the door line
    for (int i = 0; i < 20; ++i) line.frame({});  // lost for 2 s, meanwhile walks through
    line.walk(1, {5, 1}, {4.5, 1}, 5);            // found again on its left: in
    CHECK(line.count("in") == 1);
    CHECK(line.state.total[1].entries == 1);

    Run room;  // into the room, lost inside, found again outside
    room.walk(2, {-1, 1.5}, {1, 1.5}, 10);
    REQUIRE(room.count("enter") == 1);
    for (int i = 0; i < 20; ++i) room.frame({});
    CHECK(room.count("exit", "lost") == 1);
    CHECK(pz::occupancy(room.state, 0) == 0);
    room.walk(2, {-1, 1.5}, {-2, 1.5}, 5);
    CHECK(room.count("exit", "unseen") == 1);  // counted once, with its dwell
    CHECK(room.state.total[0].exits == 1);
    CHECK(room.state.total[0].visits == 1);
    CHECK(room.state.total[0].dwell_sum_s > 2.0);

    Run back;  // lost outside the room, found inside: an entry
    back.walk(3, {-2, 1.5}, {-1, 1.5}, 5);
    for (int i = 0; i < 10; ++i) back.frame({});
    back.walk(3, {1, 1.5}, {2, 1.5}, 5);
    CHECK(back.count("enter") == 1);
    CHECK(pz::occupancy(back.state, 0) == 1);

    Run same;  // lost inside and found inside: no count, the visit goes on
    same.walk(4, {-1, 1.5}, {1, 1.5}, 10);
    for (int i = 0; i < 10; ++i) same.frame({});
    same.walk(4, {1.5, 1.5}, {2, 1.5}, 5);
    CHECK(same.count("enter") == 1);
    CHECK(same.count("enter", "born") == 1);
    CHECK(pz::occupancy(same.state, 0) == 1);
    CHECK(same.state.total[0].entries == 1);

    Run late;  // found again after kRememberEndedS: a new person as far as zones go
    late.walk(5, {8, 1}, {7, 1}, 5);
    for (int i = 0; i < int(pz::kRememberEndedS * 10) + 10; ++i) late.frame({});
    late.walk(5, {5, 1}, {4.5, 1}, 5);
    CHECK(late.count("in") == 0);
}

// A track that ends while coasting, predicted across a line or out of a zone, left the view
// there (a doorway the sensor does not see into): one crossing each, counted kHoldCoastedS
// after its end; one predicted back on its own side, or ending where it was last seen, counts
// nothing.
TEST_CASE("zones: a track that ends coasting across a line or out of a zone has crossed",
          "[zones]") {
    Run r;
    r.walk(1, {2, 1.5}, {3.5, 1.5}, 10);  // inside the room, left of the door line
    for (double x = 3.6; x < 7.5; x += 0.1) r.frame({{1, x, 1.5, 1.0, false}});  // coasting
    CHECK(r.count("exit") == 0);  // coasting moves nobody while it coasts
    CHECK(r.count("out") == 0);
    r.frame({});  // the hidden track ends beyond both: its visit ends, the crossings wait
    CHECK(r.count("exit", "lost") == 1);
    CHECK(pz::occupancy(r.state, 0) == 0);
    for (int i = 0; i < 9; ++i) r.frame({});
    CHECK(r.count("exit", "coasted") + r.count("out", "coasted") == 0);
    r.frame({});  // kHoldCoastedS after the end
    CHECK(r.count("exit", "coasted") == 1);
    CHECK(r.count("out", "coasted") == 1);
    CHECK(r.state.total[0].exits == 1);
    CHECK(r.state.total[1].exits == 1);
    CHECK(pz::occupancy(r.state, 0) == 0);
    r.walk(1, {7, 1.5}, {7.5, 1.5}, 5);  // its id found again beyond the line: no second count
    CHECK(r.state.total[1].exits == 1);
    CHECK(r.state.total[1].entries == 0);

    Run stay;  // coasting but predicted inside, then ended: lost, nothing counted
    stay.walk(2, {2, 1.5}, {3, 1.5}, 10);
    for (int i = 0; i < 5; ++i) stay.frame({{2, 3.1, 1.5, 1.0, false}});
    stay.frame({});
    CHECK(stay.count("exit", "lost") == 1);
    CHECK(stay.state.total[0].exits == 0);
    CHECK(stay.state.total[1].exits + stay.state.total[1].entries == 0);
}

// The crowd scene's extra `east enter` (docs/zones.md): a hidden track's prediction ran on
// through a wall while the person had turned round; the tracker deleted it and one scan later
// gave its id to the person found again inside. That was no crossing out and no way back in.
// Found again beyond the line instead, it did cross: counted once, as crossed.
TEST_CASE("zones: a coasted crossing is dropped when the id is found again on its old side",
          "[zones]") {
    Run r;
    r.walk(1, {-1, 1.5}, {3.5, 1.5}, 45);  // walks in
    for (double x = 3.6; x < 7.5; x += 0.1) r.frame({{1, x, 1.5, 1.0, false}});
    r.frame({});                           // ended, predicted beyond the line and out of the room
    r.walk(1, {3.4, 1.5}, {3.0, 1.5}, 4);  // 0.1 s later: the same id, inside, seen
    for (int i = 0; i < 30; ++i) r.frame({{1, 3.0, 1.5, 1.0, true}});
    CHECK(r.state.total[0].entries == 1);  // the first walk in only
    CHECK(r.state.total[0].exits == 0);
    CHECK(r.state.total[1].entries + r.state.total[1].exits == 0);
    CHECK(pz::occupancy(r.state, 0) == 1);  // still inside, its visit going on
    r.walk(1, {3.0, 1.5}, {-1.0, 1.5}, 20);
    REQUIRE(r.state.total[0].visits == 1);
    CHECK(r.state.total[0].dwell_sum_s > 6.0);  // from the first entry

    Run out;  // found again beyond the line within the hold: it crossed after all
    out.walk(2, {2, 1.5}, {3.5, 1.5}, 10);
    for (double x = 3.6; x < 7.5; x += 0.1) out.frame({{2, x, 1.5, 1.0, false}});
    out.frame({});
    out.walk(2, {7.0, 1.5}, {7.5, 1.5}, 5);
    for (int i = 0; i < 20; ++i) out.frame({{2, 7.5, 1.5, 1.0, true}});
    CHECK(out.state.total[0].exits == 1);  // unseen: it ended inside, found outside
    CHECK(out.count("exit", "unseen") == 1);
    CHECK(out.state.total[1].exits == 1);  // crossed the door line, once
    CHECK(out.count("out", "coasted") == 0);
}

// A person first seen (tentative) before the door line and the room's edge, confirmed after
// both: the crossings made while tentative are counted at the confirmation with their own time
// (late_s the wait), and the occupancy counts them only once confirmed. A tentative track that
// never is confirmed counts nothing and leaves nothing behind.
TEST_CASE("zones: crossings made while tentative count once the track is confirmed", "[zones]") {
    Run r;
    auto tentative = [](int64_t id, double x) {
        pz::TrackPoint p{id, x, 1.5, 1.0, true};
        p.tentative = true;
        return p;
    };
    for (double x : {6.4, 6.2, 5.9, 5.6}) r.frame({tentative(1, x)});  // over the line, west
    for (double x : {4.3, 4.0, 3.7}) r.frame({tentative(1, x)});       // into the room
    CHECK(r.events.empty());
    CHECK(pz::occupancy(r.state, 0) == 0);
    r.frame({{1, 3.4, 1.5, 1.0, true}});  // confirmed
    CHECK(r.count("in") == 1);            // the line: right (east) to left
    CHECK(r.count("enter") == 1);         // crossed, not born
    CHECK(r.state.total[1].entries == 1);
    CHECK(r.state.total[0].entries == 1);
    CHECK(pz::occupancy(r.state, 0) == 1);
    for (const auto& e : r.events) {  // the frame of the crossing, not of the confirmation
        CHECK(e.time_s + e.late_s == Approx(r.t));
        CHECK(e.time_s == Approx(e.event == "in" ? 0.4 : 0.7));  // 5.6 past the line, 3.7 in
    }

    Run never;  // tentative across the line and into the room, then dropped: nobody
    for (double x : {6.4, 6.0, 5.6, 4.3, 3.9}) never.frame({tentative(2, x)});
    for (int i = 0; i < 30; ++i) never.frame({});
    CHECK(never.events.empty());
    CHECK(never.state.total[0].entries + never.state.total[1].entries == 0);
    never.walk(2, {3.5, 1.5}, {3.0, 1.5}, 5);  // the id confirmed later, inside: born there
    CHECK(never.count("enter", "born") == 1);
    CHECK(never.state.total[0].entries == 0);
}

TEST_CASE("zones: exclude zones hide tracks born there for good, others while inside", "[zones]") {
    Run r;
    CHECK(pz::reported(r.set, r.state, {{1, 10.5, 0.5, 1, true}}) == std::vector<bool>{false});
    CHECK(pz::reported(r.set, r.state, {{1, 12, 0.5, 1, true}}) == std::vector<bool>{false});
    CHECK(pz::reported(r.set, r.state, {{1, 12, 0.5, 1, true}, {2, 9, 0.5, 1, true}}) ==
          std::vector<bool>{false, true});
    CHECK(pz::reported(r.set, r.state, {{2, 10.5, 0.5, 1, true}}) == std::vector<bool>{false});
    CHECK(pz::reported(r.set, r.state, {{2, 12, 0.5, 1, true}}) == std::vector<bool>{true});
}

TEST_CASE("zones: height bands and the site pose", "[zones]") {
    auto set = pz::parse_zones(
        "zones:\n  - {name: mezzanine, kind: count, polygon: [[0,0],[4,0],[4,4]], height: [3, "
        "5]}\n",
        "z.yaml");
    REQUIRE(set.zones.size() == 1);
    auto state = pz::make_state(set);
    pz::update(set, state, 0, {{1, 3, 1, 1.0, true}});  // below the band
    CHECK(pz::occupancy(state, 0) == 0);
    pz::update(set, state, 0.1, {{1, 3, 1, 4.0, true}});
    CHECK(pz::occupancy(state, 0) == 1);

    const pz::SitePose pose{10, 20, 2.5, 90, 0, 0};
    const pz::Vec3 p = pz::to_site(pose, {1, 0, -1});
    CHECK(p.x == Approx(10).margin(1e-9));
    CHECK(p.y == Approx(21));
    CHECK(p.z == Approx(1.5));
    const pz::SitePose tilted{1, 2, 3, 30, 10, -5};
    const pz::Vec3 back = pz::to_sensor(tilted, pz::to_site(tilted, {3, -2, 0.5}));
    CHECK(back.x == Approx(3));
    CHECK(back.y == Approx(-2));
    CHECK(back.z == Approx(0.5));
}

TEST_CASE("zones: a bad zones file names its line and field", "[zones]") {
    auto error_of = [](const std::string& text) {
        try {
            pz::parse_zones(text, "bad.yaml");
        } catch (const pz::ZoneFileError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    CHECK(error_of("zones:\n  - {name: a, kind: count, polygon: [[0,0],[1,1]]}\n") ==
          "bad.yaml:2:37: zones[0].polygon: needs at least 3 points, got 2");
    CHECK(error_of("zones:\n  - {name: a, kind: door, line: [[0,0],[1,1]]}\n") ==
          "bad.yaml:2:21: zones[0].kind: unknown kind 'door' (expected count, line or exclude)");
    CHECK(error_of("zones:\n  - {name: a, kind: line, polygon: [[0,0],[1,1],[0,1]]}\n") ==
          "bad.yaml:2:5: zones[0]: line zone needs 'line'");
    CHECK(error_of("zones:\n  - {name: a, kind: line, line: [[0,0],[1,x]]}\n") ==
          "bad.yaml:2:40: zones[0].line[1]: expected a number, got 'x'");
    CHECK(error_of("zones:\n  - {name: a, kind: line, line: [[0,0],[1,1]]}\n  - {name: a, kind: "
                   "line, line: [[0,0],[1,1]]}\n") ==
          "bad.yaml:3:5: zones[1]: a second zone named 'a'");
    CHECK(error_of("zone: []\n") == "bad.yaml:1:1: zone: unknown key (zones, hysteresis_m)");
    CHECK(error_of("zones: [\n").rfind("bad.yaml:", 0) == 0);
}
