// The scorer on hand-made truth/track files whose metrics are worked out by hand in comments.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "persontrack/eval/metrics.h"
#include "support/paths.h"

using namespace persontrack::eval;

namespace {

struct P {  // a truth object
    int id;
    double x, y;
    int points = 100;
    bool visible = true;
    const char* kind = "cart";
};
struct T {  // an output track
    int id;
    double x, y;
    const char* state = "confirmed";
};

std::string truth_line(int frame, const std::vector<P>& persons,
                       const std::vector<P>& movers = {}) {
    auto objs = [](const std::vector<P>& v, bool mover) {
        std::string s = "[";
        for (size_t i = 0; i < v.size(); ++i) {
            char b[256];
            std::snprintf(b, sizeof b,
                          "%s{\"id\":%d,%s\"x\":%.4f,\"y\":%.4f,\"z\":0.9,\"width\":0.5,"
                          "\"length\":0.4,\"height\":1.8,\"heading\":0,\"points\":%d,"
                          "\"visible\":%s}",
                          i ? "," : "", v[i].id,
                          mover ? (std::string("\"kind\":\"") + v[i].kind + "\",").c_str() : "",
                          v[i].x, v[i].y, v[i].points, v[i].visible ? "true" : "false");
            s += b;
        }
        return s + "]";
    };
    return "{\"frame_id\":" + std::to_string(frame) + ",\"sensor_time_ns\":\"" +
           std::to_string(1000000000ull + frame * 100000000ull) +
           "\",\"persons\":" + objs(persons, false) + ",\"movers\":" + objs(movers, true) + "}\n";
}

std::string tracks_line(int frame, const std::vector<T>& tracks, double latency = 2.0) {
    std::string s = "{\"class\":\"TRACKS\",\"frame_id\":" + std::to_string(frame) +
                    ",\"sensor_time_ns\":\"0\",\"time\":\"1970-01-01T00:00:00.000Z\","
                    "\"latency_ms\":" +
                    std::to_string(latency) + ",\"tracks\":[";
    for (size_t i = 0; i < tracks.size(); ++i) {
        char b[200];
        std::snprintf(b, sizeof b, "%s{\"id\":%d,\"state\":\"%s\",\"x\":%.4f,\"y\":%.4f,\"z\":0.9}",
                      i ? "," : "", tracks[i].id, tracks[i].state, tracks[i].x, tracks[i].y);
        s += b;
    }
    return s + "]}\n";
}

Metrics run(const std::string& truth, const std::string& tracks) {
    return score(parse_truth(truth, "truth.jsonl"), parse_tracks(tracks, "tracks.jsonl"));
}

}  // namespace

TEST_CASE("scorer: a miss, a track loss, an ID switch and a false track, counted by hand") {
    // Person 1 walks along x and is followed by track 10 (0.1 m off) in all 6 frames.
    // Person 2 stands at (5,0): track 20 (0.2 m off) in frames 1-3, nothing in frame 4
    // (a miss and a track loss), then a new track 21 in frames 5-6 (one ID switch).
    // Frame 2 has a stray track 99 far from everybody (a false positive).
    std::string truth, tracks;
    for (int f = 1; f <= 6; ++f) {
        const double x1 = 1 + 0.1 * f;
        truth += truth_line(f, {{1, x1, 0}, {2, 5, 0}});
        std::vector<T> t = {{10, x1, 0.1}};
        if (f <= 3) t.push_back({20, 5, 0.2});
        if (f >= 5) t.push_back({21, 5.2, 0});
        if (f == 2) t.push_back({99, 10, 10});
        tracks += tracks_line(f, t);
    }
    const Metrics m = run(truth, tracks);
    CHECK(m.truth_frames == 6);
    CHECK(m.processed_frames == 6);
    CHECK(m.gt_visible == 12);
    CHECK(m.tp == 11);
    CHECK(m.fn == 1);
    CHECK(m.fp == 1);
    CHECK(m.id_switches == 1);
    CHECK(m.track_losses == 1);
    CHECK(m.precision() == Approx(11.0 / 12));
    CHECK(m.recall() == Approx(11.0 / 12));
    CHECK(m.accuracy() == Approx(11.0 / 12));        // TP / GT (eq. 5.1)
    CHECK(m.table_accuracy() == Approx(11.0 / 13));  // TP / (TP + FP + FN), as the thesis's tables
    CHECK(m.f1() == Approx(11.0 / 12));
    CHECK(m.mota() == Approx(1.0 - 3.0 / 12));            // (FN + FP + IDSW) / GT
    CHECK(m.motp() == Approx((6 * 0.1 + 5 * 0.2) / 11));  // mean matched distance
    CHECK(m.frequency() == 1.0);
    CHECK(m.fps == Approx(10.0));
    CHECK(m.track_ids == 4);
    CHECK(m.false_track_ids == 1);  // only 99 never sat on a person
    REQUIRE(m.persons.size() == 2);
    CHECK(m.persons[1].id == 2);
    CHECK(m.persons[1].matched == 5);
    CHECK(m.persons[1].id_switches == 1);
    CHECK(m.persons[1].losses == 1);
    CHECK(m.persons[0].id_switches == 0);

    // The same errors as events, in frame order, with where they happened.
    ScoreParams p;
    p.record_events = true;
    const Metrics e = score(parse_truth(truth, "t"), parse_tracks(tracks, "k"), p);
    REQUIRE(e.events.size() == 4);
    CHECK(e.events[0].kind == "FP");
    CHECK(e.events[0].frame_id == 2);
    CHECK(e.events[0].track == 99);
    CHECK(e.events[0].x == 10.0);
    CHECK(e.events[1].kind == "FN");
    CHECK(e.events[1].frame_id == 4);
    CHECK(e.events[1].person == 2);
    CHECK(e.events[2].kind == "LOSS");
    CHECK(e.events[3].kind == "IDSW");
    CHECK(e.events[3].frame_id == 5);
    CHECK(e.events[3].track == 21);
    CHECK(m.events.empty());  // not recorded unless asked
    const std::string lines = events_jsonl(e);
    CHECK(std::count(lines.begin(), lines.end(), '\n') == 4);
}

TEST_CASE("scorer: the 0.5 m gate is in the ground plane only") {
    // 0.49 m away in x,y (and 1 m off in z, ignored) matches; 0.51 m is a miss plus a false track.
    const std::string truth = truth_line(1, {{1, 0, 0}}) + truth_line(2, {{1, 0, 0}});
    const std::string tracks =
        "{\"class\":\"TRACKS\",\"frame_id\":1,\"tracks\":[{\"id\":1,\"state\":\"confirmed\","
        "\"x\":0.3,\"y\":0.392,\"z\":1.9}]}\n" +
        tracks_line(2, {{1, 0.51, 0}});
    const Metrics m = run(truth, tracks);
    CHECK(m.tp == 1);
    CHECK(m.fn == 1);
    CHECK(m.fp == 1);
    CHECK(m.track_losses == 1);  // matched in frame 1, still visible, unmatched in frame 2
}

TEST_CASE("scorer: keeps pairings across frames instead of swapping on nearer distances") {
    // Two persons 0.4 m apart pass close; in frame 2 the tracks are each nearer the other
    // person (0.02 m) than their own (0.08 m). Both pairings lie within the gate, so CLEAR-MOT
    // keeps the existing ones: no ID switch. A pure nearest-distance assignment would count 2.
    const std::string truth =
        truth_line(1, {{1, 0, 0}, {2, 0.4, 0}}) + truth_line(2, {{1, 0.2, 0}, {2, 0.3, 0}});
    const std::string tracks =
        tracks_line(1, {{7, 0, 0}, {8, 0.4, 0}}) + tracks_line(2, {{7, 0.28, 0}, {8, 0.22, 0}});
    const Metrics m = run(truth, tracks);
    CHECK(m.tp == 4);
    CHECK(m.id_switches == 0);
    CHECK(m.motp() == Approx((0 + 0 + 0.08 + 0.08) / 4));
}

TEST_CASE("scorer: the assignment maximises matches rather than taking the nearest first") {
    // Track 5 is nearest person 1 (0.1 m) but is also within the gate of person 2 (0.45 m);
    // track 6 can only reach person 1 (0.3 m). The best assignment matches both.
    const std::string truth = truth_line(1, {{1, 0, 0}, {2, 0.55, 0}});
    const std::string tracks = tracks_line(1, {{5, 0.1, 0}, {6, -0.3, 0}});
    const Metrics m = run(truth, tracks);
    CHECK(m.tp == 2);
    CHECK(m.fp == 0);
    CHECK(m.fn == 0);
}

TEST_CASE("scorer: hidden persons are neither missed nor false") {
    // Frame 1: person visible and tracked. Frame 2: only 5 points (< 20): the track that stays
    // on it is a hidden match, not a false positive; and no track there would not be a miss.
    // Frame 3: visible flag false, no track: nothing counted against recall.
    const std::string truth = truth_line(1, {{1, 0, 0}}) + truth_line(2, {{1, 0, 0, 5}}) +
                              truth_line(3, {{1, 0, 0, 300, false}});
    const std::string tracks =
        tracks_line(1, {{3, 0, 0}}) + tracks_line(2, {{3, 0.1, 0}}) + tracks_line(3, {});
    const Metrics m = run(truth, tracks);
    CHECK(m.gt_visible == 1);
    CHECK(m.gt_present == 3);
    CHECK(m.tp == 1);
    CHECK(m.hidden_matches == 1);
    CHECK(m.fp == 0);
    CHECK(m.fn == 0);
    CHECK(m.track_losses == 0);
    CHECK(m.recall() == 1.0);
    CHECK(m.accuracy() == 1.0);
}

TEST_CASE("scorer: tracks on a mover are false tracks - tentative tracks are not scored") {
    // The cart at (3,3) gets confirmed track 40 in frames 2-3 and tentative track 41 always.
    std::string truth, tracks;
    for (int f = 1; f <= 3; ++f) {
        truth += truth_line(f, {}, {{101, 3, 3}});
        std::vector<T> t = {{41, 3, 3, "tentative"}};
        if (f >= 2) t.push_back({40, 3.1, 3});
        tracks += tracks_line(f, t);
    }
    const Metrics m = run(truth, tracks);
    CHECK(m.fp == 2);
    CHECK(m.mover_false_frames == 2);
    CHECK(m.mover_false_tracks == 1);
    CHECK(m.track_ids == 1);  // 41 never counted
    CHECK(m.gt_visible == 0);
    CHECK(m.precision() == 0.0);
}

TEST_CASE("scorer: an empty scene with no tracks is perfect, with one track it is not") {
    const std::string truth = truth_line(1, {}) + truth_line(2, {});
    CHECK(run(truth, tracks_line(1, {}) + tracks_line(2, {})).mota() == 1.0);
    const Metrics bad = run(truth, tracks_line(1, {}) + tracks_line(2, {{1, 0, 0}}));
    CHECK(bad.fp == 1);
    CHECK(bad.false_track_ids == 1);
    CHECK(bad.precision() == 0.0);
}

TEST_CASE("scorer: frequency counts processed frames - skipped frames are not scored") {
    // 10 truth frames, the pipeline output 8 (frames 4 and 7 skipped) plus a stray frame 99
    // and a repeated frame 5, both ignored. Latencies 1..8 ms: median 4.5 ms.
    std::string truth, tracks;
    int k = 0;
    for (int f = 0; f < 10; ++f) {
        truth += truth_line(f, {{1, 0, 0}});
        if (f == 4 || f == 7) continue;
        tracks += tracks_line(f, {{1, 0, 0}}, ++k);
    }
    tracks += tracks_line(99, {}) + tracks_line(5, {});
    const Metrics m = run(truth, tracks);
    CHECK(m.frequency() == Approx(0.8));
    CHECK(m.processed_frames == 8);
    CHECK(m.extra_frames == 1);
    CHECK(m.duplicate_frames == 1);
    CHECK(m.tp == 8);
    CHECK(m.fn == 0);
    CHECK(m.latency_median_ms == Approx(4.5));
    CHECK(m.latency_max_ms == Approx(8.0));
}

TEST_CASE("scorer: 16-bit frame ids wrap around without losing the match") {
    std::string truth, tracks;
    for (int f : {65534, 65535, 0, 1}) {
        truth += truth_line(f, {{1, 0, 0}});
        tracks += tracks_line(f, {{1, 0, 0}});
    }
    const Metrics m = run(truth, tracks);
    CHECK(m.processed_frames == 4);
    CHECK(m.extra_frames == 0);
    CHECK(m.tp == 4);
}

TEST_CASE("readers: malformed lines give one-line errors naming file, line and field") {
    auto msg = [](auto fn) {
        try {
            fn();
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    CHECK(msg([] { parse_truth("{\"frame_id\":1}\n{oops\n", "t.jsonl"); }) ==
          "t.jsonl:2: not JSON");
    CHECK(msg([] {
              parse_truth(
                  "{\"frame_id\":1,\"persons\":[{\"id\":1,\"y\":0,\"points\":3,"
                  "\"visible\":true}]}",
                  "t.jsonl");
          }) == "t.jsonl:1: field 'persons[0].x': missing");
    CHECK(msg([] { parse_truth("{\"frame_id\":-4}", "t.jsonl"); }) ==
          "t.jsonl:1: field 'frame_id': not a non-negative integer");
    CHECK(msg([] {
              parse_tracks(
                  "\n{\"class\":\"TRACKS\",\"frame_id\":1,\"sensor_time_ns\":\"12a\","
                  "\"tracks\":[]}",
                  "k.jsonl");
          }) == "k.jsonl:2: field 'sensor_time_ns': not a string of digits");
    CHECK(msg([] {
              parse_tracks(
                  "{\"class\":\"TRACKS\",\"frame_id\":1,\"tracks\":[{\"id\":1,"
                  "\"state\":\"confirmed\",\"x\":\"a\",\"y\":0}]}",
                  "k.jsonl");
          }) == "k.jsonl:1: field 'tracks[0].x': not a number");
    CHECK(msg([] { parse_tracks("[1,2]", "k.jsonl"); }) == "k.jsonl:1: not a JSON object");
    // VERSION/STATUS lines in a recorded daemon stream are skipped, not errors.
    CHECK(parse_tracks("{\"class\":\"VERSION\"}\n{\"class\":\"STATUS\"}\n", "k").empty());
}

TEST_CASE("readers: files on disk - a missing file is a NoInputError") {
    const auto dir = pt_test::scratch_dir("eval-readers");
    const auto path = (dir / "x.truth.jsonl").string();
    std::ofstream(path) << truth_line(3, {{1, 1, 2}});
    const auto frames = read_truth(path);
    REQUIRE(frames.size() == 1);
    CHECK(frames[0].frame_id == 3);
    CHECK(frames[0].sensor_time_ns == 1300000000ull);
    CHECK(frames[0].persons[0].y == 2.0);
    CHECK_THROWS_AS(read_tracks((dir / "absent.jsonl").string()), NoInputError);
}

TEST_CASE("readers: thousands of mutated lines give InputError or frames, never a crash") {
    // Byte flips, cuts and insertions of a valid truth and tracks line: the only acceptable
    // outcomes are parsed frames or a one-line InputError (what the CLI turns into exit 65).
    const std::string truth = truth_line(7, {{1, 1.5, -2, 40}}, {{101, 3, 3}});
    const std::string tracks = tracks_line(7, {{3, 1.4, -2}, {4, 0, 0, "coasting"}});
    std::mt19937 rng(99);
    const std::string junk = "{}[],:\"0123456789.-eE truefalsenull\\";
    int parsed = 0, rejected = 0;
    for (int i = 0; i < 3000; ++i) {
        std::string s = (i % 2) ? truth : tracks;
        const int edits = 1 + int(rng() % 4);
        for (int e = 0; e < edits && !s.empty(); ++e) {
            const size_t at = rng() % s.size();
            switch (rng() % 3) {
                case 0:
                    s[at] = junk[rng() % junk.size()];
                    break;
                case 1:
                    s.erase(at, 1 + rng() % 8);
                    break;
                default:
                    s.insert(at, 1, junk[rng() % junk.size()]);
                    break;
            }
        }
        try {
            if (i % 2)
                parse_truth(s, "t");
            else
                parse_tracks(s, "k");
            ++parsed;
        } catch (const InputError& e) {
            CHECK(std::string(e.what()).find('\n') == std::string::npos);
            ++rejected;
        }
    }
    CHECK(parsed + rejected == 3000);
    CHECK(rejected > 0);
}
