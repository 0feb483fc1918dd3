// The scorer's breakdown (issue 14) on a constructed run whose every bin is worked out by hand:
// a child standing 2 m away with 25 points, always tracked; an adult walking away at 1.5 m/s
// 12-15 m out with 150 points, tracked for the first half only; a person with too few points
// (in no bin); a false track 25 m out for 5 frames.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "persontrack/eval/metrics.h"

using namespace persontrack::eval;

namespace {

TruthObject person(int id, double x, double y, double height, int points) {
    TruthObject p;
    p.id = id;
    p.kind = "person";
    p.x = x;
    p.y = y;
    p.height = height;
    p.points = points;
    p.visible = points >= 20;
    return p;
}

TrackObject track(int64_t id, double x, double y) {
    TrackObject t;
    t.id = id;
    t.state = "confirmed";
    t.x = x;
    t.y = y;
    return t;
}

struct Run {
    std::vector<TruthFrame> truth;
    std::vector<TrackFrame> tracks;
};

Run constructed() {
    Run r;
    for (int i = 0; i < 20; ++i) {
        TruthFrame g;
        g.frame_id = uint32_t(i);
        g.sensor_time_ns = 1000000000ull + uint64_t(i) * 100000000ull;  // 10 Hz
        const double x2 = 12.0 + 0.15 * i;                              // 1.5 m/s
        g.persons = {person(1, 2.0, 0.0, 1.1, 25), person(2, x2, 0.0, i % 4 ? 1.6 : 1.85, 150),
                     person(3, 5.0, 3.0, 1.7, 10)};
        TrackFrame t;
        t.frame_id = g.frame_id;
        t.tracks.push_back(track(1, 2.05, 0.0));
        if (i < 10) t.tracks.push_back(track(2, x2 + 0.1, 0.0));
        if (i < 5) t.tracks.push_back(track(9, 25.0, 0.0));
        r.truth.push_back(g);
        r.tracks.push_back(t);
    }
    return r;
}

const BinCount& at(const Axis& a, const std::string& label) {
    for (size_t i = 0; i < a.bins.size(); ++i)
        if (a.label(i) == label) return a.bins[i];
    FAIL("no bin " << label << " in " << a.name);
    return a.bins.front();
}

}  // namespace

TEST_CASE("the breakdown bins each person-frame by range, points, stature and speed",
          "[eval][breakdown]") {
    const Run r = constructed();
    ScoreParams p;
    p.breakdown = true;
    const Metrics m = score(r.truth, r.tracks, p);
    REQUIRE(m.has_breakdown);
    CHECK(m.tp == 30);
    CHECK(m.fn == 10);
    CHECK(m.fp == 5);
    const Breakdown& b = m.breakdown;
    // Range: the child at 2 m, the adult at 12-14.85 m, the false track at 25 m.
    CHECK(at(b.range, "0-3").tp == 20);
    CHECK(at(b.range, "0-3").fn == 0);
    CHECK(at(b.range, "10-15").tp == 10);
    CHECK(at(b.range, "10-15").fn == 10);
    CHECK(at(b.range, "20-30").fp == 5);
    CHECK(at(b.range, "3-6").tp + at(b.range, "3-6").fn == 0);  // person 3 is not visible
    // Points: 25 and 150.
    CHECK(at(b.points, "20-30").tp == 20);
    CHECK(at(b.points, "100-200").tp == 10);
    CHECK(at(b.points, "100-200").fn == 10);
    CHECK(at(b.points, "200+").tp + at(b.points, "200+").fn == 0);
    // Stature: the child 1.1 m; the adult's tallest truth height (1.85) even when crouched.
    CHECK(at(b.height, "0-1.2").tp == 20);
    CHECK(at(b.height, "1.8+").tp == 10);
    CHECK(at(b.height, "1.8+").fn == 10);
    CHECK(at(b.height, "1.6-1.8").tp + at(b.height, "1.6-1.8").fn == 0);
    // Speed: standing still, and 1.5 m/s.
    CHECK(at(b.speed, "0-0.2").tp == 20);
    CHECK(at(b.speed, "1-2").tp == 10);
    CHECK(at(b.speed, "1-2").fn == 10);
    // Every axis of persons sums to the run's TP and FN.
    for (const Axis* a : b.axes()) {
        int64_t tp = 0, fn = 0;
        for (const auto& c : a->bins) tp += c.tp, fn += c.fn;
        CHECK(tp == m.tp);
        CHECK(fn == m.fn);
    }
}

TEST_CASE("the breakdown is in the JSON only when asked for", "[eval][breakdown]") {
    const Run r = constructed();
    CHECK(nlohmann::json::parse(metrics_json(score(r.truth, r.tracks))).count("breakdown") == 0);
    ScoreParams p;
    p.breakdown = true;
    const auto j = nlohmann::json::parse(metrics_json(score(r.truth, r.tracks, p)));
    REQUIRE(j.count("breakdown") == 1);
    const auto& range = j["breakdown"]["range_m"];
    CHECK(range[0]["bin"] == "0-3");
    CHECK(range[0]["recall"] == 1.0);
    CHECK(range[0]["precision"] == 1.0);
    CHECK(range[3]["bin"] == "10-15");
    CHECK(range[3]["recall"] == 0.5);
    CHECK(range[5]["bin"] == "20-30");
    CHECK(range[5]["precision"] == 0.0);
    CHECK(range[1]["recall"].is_null());
    CHECK(j["breakdown"]["points"][0].count("fp") == 0);  // FPs have no points
}
