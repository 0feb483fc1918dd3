// End to end: simulated scenarios -> pcap -> replay (decoder + pipeline) -> scorer, asserting the
// targets of issue 5 on short cuts of the suite, so a regression in any stage fails here.
#include <catch2/catch.hpp>
#include <filesystem>
#include <map>

#include "persontrack/daemon/offline_replay.h"
#include "persontrack/eval/metrics.h"
#include "persontrack/perception/params.h"
#include "persontrack/sim/scenario.h"
#include "persontrack/sim/simulator.h"
#include "support/paths.h"

using namespace persontrack;
namespace fs = std::filesystem;

namespace {

constexpr int kFrames = 150;  // 15 s at 10 Hz: long enough that start-up is a few % of it

struct RemoveAtExit {
    fs::path dir;
    ~RemoveAtExit() {
        std::error_code ec;
        fs::remove_all(dir, ec);
    }
};

struct Capture {
    std::string pcap, truth, meta;
};

// Each scenario is simulated once per test run and shared by the test cases.
const Capture& simulated(const std::string& name, int frames = kFrames) {
    static std::map<std::string, Capture> cache;
    const std::string key = name + "/" + std::to_string(frames);
    auto it = cache.find(key);
    if (it != cache.end()) return it->second;
    const fs::path yaml = pt_test::source_dir() / "tools" / "scenarios" / (name + ".yaml");
    INFO("scenario file " << yaml);
    REQUIRE(fs::exists(yaml));  // a missing scenario is a failure, never a skip
    const fs::path dir = pt_test::scratch_dir("e2e");
    static const RemoveAtExit cleanup{dir};  // the captures are ~0.4 MB a frame
    Capture c{(dir / (name + ".pcap")).string(), (dir / (name + ".truth.jsonl")).string(),
              (dir / (name + ".json")).string()};
    sim::Simulator simulator(sim::load_scenario(yaml.string()), 1);
    sim::write_simulation(simulator, c.pcap, c.truth, c.meta, frames);
    return cache.emplace(key, c).first->second;
}

struct Run {
    eval::Metrics metrics;
    daemon::ReplayStats stats;
    std::string tracks;
};

Run replay_and_score(const Capture& c, const perception::PipelineParams& params, double rate = 0) {
    daemon::ReplayOptions o;
    o.pcap_path = c.pcap;  // metadata found beside it by name
    o.params = params;
    o.rate = rate;
    o.virtual_clock = true;
    o.zero_latency = true;
    Run r;
    r.stats = daemon::run_offline_replay(
        o,
        [&](const perception::FrameResult&, const std::string& line) { r.tracks += line + "\n"; });
    r.metrics = eval::score(eval::read_truth(c.truth), eval::parse_tracks(r.tracks, "replay"));
    return r;
}

Run replay_and_score(const Capture& c, const std::string& preset, double rate = 0) {
    return replay_and_score(c, perception::preset_params(preset), rate);
}

// The issue-5 targets for the default preset on a scenario with persons in it.
void check_person_targets(const eval::Metrics& m) {
    INFO(eval::metrics_text(m));
    REQUIRE(m.gt_visible > 0);
    CHECK(m.frequency() == 1.0);  // full-speed replay: every frame processed
    CHECK(m.precision() >= 0.99);
    CHECK(m.recall() >= 0.95);
    CHECK(m.f1() >= 0.97);
    CHECK(m.mota() >= 0.93);
    CHECK(m.id_switches <= 1);
    CHECK(m.mover_false_tracks == 0);
}

}  // namespace

TEST_CASE("e2e baseline: one walking person is tracked to the issue-5 targets") {
    check_person_targets(replay_and_score(simulated("baseline"), "default").metrics);
}

TEST_CASE("e2e near-sensor: a person 1 m away, cut off by the field of view, is tracked") {
    // Frames 30-90 pass 0.9-1.5 m from the sensor, where under 0.8 m of the person is in view:
    // the rows of the image (not the elevations) tell the classifier the object is cut off.
    check_person_targets(replay_and_score(simulated("near-sensor", 120), "default").metrics);
}

TEST_CASE("e2e crowd: eight persons, pairs side by side, are told apart") {
    // Two pairs walk shoulder to shoulder: the chaining joins each pair, the head split must
    // part them again (recall was ~60 % without). A room corner revealed after start-up must not
    // be reported as a person (new tracks that never moved are held, then absorbed).
    const Capture& c = simulated("crowd", 120);
    const auto m = replay_and_score(c, "default").metrics;
    INFO(eval::metrics_text(m));
    CHECK(m.recall() >= 0.85);
    CHECK(m.precision() >= 0.97);
    CHECK(m.mover_false_tracks == 0);
    // Person 2, hidden behind person 7 from ~8 s, steps out 2.5 m from where their track was
    // left standing (at ~10 s): the new track takes that hidden track's id (revive_stale_s).
    CHECK(m.id_switches == 0);
    perception::PipelineParams off = perception::preset_params("default");
    off.tracker.revive_stale_s = 0;
    const auto without = replay_and_score(c, off).metrics;
    INFO("without taking over hidden tracks: " << eval::metrics_text(without));
    CHECK(without.id_switches > m.id_switches);  // the takeover is what keeps the id
}

TEST_CASE("e2e two-persons: each person who leaves through a doorway and comes back keeps the id") {
    // Person 2 leaves by the south doorway at ~11 s and is back at ~23 s, person 1 leaves by the
    // north one and is back at ~31 s: both tracks are long deleted by then. Re-identification
    // gives each the id it had (0 switches); with it off each return is a switch.
    const Capture& c = simulated("two-persons", 330);
    const auto m = replay_and_score(c, "default").metrics;
    INFO(eval::metrics_text(m));
    CHECK(m.id_switches == 0);
    CHECK(m.precision() >= 0.99);
    // Person 2 stands against a desk at start-up: split off it, they are tracked from frame 2;
    // merged with it, not until they step away (~9 frames, 2 points of recall, later).
    CHECK(m.recall() >= 0.93);
    perception::PipelineParams merged = perception::preset_params("default");
    merged.segmentation.split_furniture = false;
    const auto with_desk = replay_and_score(c, merged).metrics;
    INFO("without the furniture split: " << eval::metrics_text(with_desk));
    CHECK(with_desk.recall() <= m.recall() - 0.015);
    perception::PipelineParams off = perception::preset_params("default");
    off.tracker.revive_s = 0;
    const auto without = replay_and_score(c, off).metrics;
    INFO("without re-identification: " << eval::metrics_text(without));
    CHECK(without.id_switches >= 2);  // each of the two returns is a new id
}

TEST_CASE("e2e empty: no confirmed track in an empty room") {
    const auto m = replay_and_score(simulated("empty"), "default").metrics;
    INFO(eval::metrics_text(m));
    CHECK(m.processed_frames == kFrames);
    CHECK(m.track_ids == 0);
    CHECK(m.scored_track_frames == 0);
}

TEST_CASE("e2e non-person: the cart never gets a confirmed track") {
    const auto m = replay_and_score(simulated("non-person"), "default").metrics;
    INFO(eval::metrics_text(m));
    CHECK(m.mover_false_tracks == 0);
    CHECK(m.mover_false_frames == 0);
    CHECK(m.false_track_ids == 0);  // nor anywhere else: every confirmed track is on a person
    if (m.gt_visible > 0) check_person_targets(m);  // persons walking by must still be tracked
}

TEST_CASE("e2e standing-start: a person standing still from frame 0 is tracked from the start") {
    const auto m = replay_and_score(simulated("standing-start"), "default").metrics;
    check_person_targets(m);
    INFO(eval::metrics_text(m));
    for (const auto& p : m.persons) {
        if (p.first_visible_frame != 0) continue;  // only those present from the first scan
        // Background model (1 + 4 calibration scans) plus 3 confirming scans: under 1 s.
        CHECK(p.first_match_frame >= 0);
        CHECK(p.first_match_frame <= 10);
    }
}

TEST_CASE("e2e replay is deterministic for a given capture and config") {
    const Capture& c = simulated("baseline");
    const Run a = replay_and_score(c, "paper");
    const Run b = replay_and_score(c, "paper");
    CHECK(a.stats.processed == a.stats.scans);
    REQUIRE(!a.tracks.empty());
    CHECK(a.tracks == b.tracks);  // byte for byte, latency fixed at 0
}

TEST_CASE("e2e paced replay skips the frames a busy worker could not take") {
    // At a million times real time scans arrive every ~0.1 us, far faster than any pipeline:
    // the newest-wins rule must skip most, still process the first and the last, and the
    // scorer's frequency must equal processed / total.
    const Capture& c = simulated("baseline");
    const Run r = replay_and_score(c, "default", 1e6);
    INFO("processed " << r.stats.processed << ", skipped " << r.stats.skipped);
    CHECK(r.stats.scans == uint64_t(kFrames));
    CHECK(r.stats.processed + r.stats.skipped == r.stats.scans);
    CHECK(r.stats.skipped > 0);
    CHECK(r.stats.processed >= 2);
    CHECK(r.metrics.processed_frames == int64_t(r.stats.processed));
    CHECK(r.metrics.frequency() == Approx(double(r.stats.processed) / kFrames));
}

TEST_CASE("e2e --rate paces by the capture timestamps on the real clock") {
    // 40 frames span 3.9 s of capture; at 20x that is >= 0.195 s of waiting for the last scan.
    // A lower bound only (pacing happened); how fast the pipeline is belongs to the benchmarks.
    const Capture& c = simulated("baseline", 40);
    daemon::ReplayOptions o;
    o.pcap_path = c.pcap;
    o.meta_path = c.meta;
    o.params = perception::preset_params("default");
    o.rate = 20;
    int lines = 0;
    const auto st = daemon::run_offline_replay(
        o, [&](const perception::FrameResult&, const std::string&) { ++lines; });
    CHECK(st.scans == 40);
    CHECK(st.processed + st.skipped == st.scans);
    CHECK(lines == int(st.processed));
    CHECK(st.wall_s >= 0.9 * st.capture_s / 20);
    CHECK(st.capture_s == Approx(3.9).margin(0.11));
}
