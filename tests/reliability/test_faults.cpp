// Packet-stream faults on a simulated scenario (baseline.yaml, 20 s), each run through the
// decoder's ScanBatcher + the Pipeline and scored against the clean run of the same scenario:
// no crash, counters that say what happened, and metrics on the clean parts (frames the fault
// did not touch, after a 1 s recovery window) within 2 points of the clean run.
#include <catch2/catch.hpp>
#include <random>

#include "fault_harness.h"

using namespace pt_rel;

namespace {

constexpr int kFrames = kBaselineFrames;
constexpr int kRecovery = 10;  // 1 s at 10 Hz

const Run& clean_run() { return clean_baseline(); }

std::set<int> all_frames(const Recording& rec) { return clean_parts(rec, {}, 0); }

// Compares the faulted run with the clean run on the clean parts of the stream.
void compare_on_clean_parts(const Recording& rec, const Run& fault, const std::set<int>& touched) {
    const std::set<int> keep = clean_parts(rec, touched, kRecovery);
    INFO(keep.size() << " clean-part frames of " << rec.frames << ", " << touched.size()
                     << " touched");
    REQUIRE(keep.size() >= 30);  // enough left to compare
    require_within_two_points(score_on(rec, clean_run(), keep), score_on(rec, fault, keep));
}

// Compares the faulted run with the clean run over every frame.
void compare_on_all_frames(const Recording& rec, const Run& fault) {
    require_within_two_points(score_on(rec, clean_run(), all_frames(rec)),
                              score_on(rec, fault, all_frames(rec)));
}

// Every frame came out of the batcher whole and was processed: nothing was lost for good.
void check_every_frame_whole(const Recording& rec, const Run& r) {
    CHECK(r.processed.size() == size_t(rec.frames));
    CHECK(r.counters.complete_scans == uint64_t(rec.frames));
    CHECK(r.counters.lost_columns == 0);
}

}  // namespace

// The reference itself: every frame assembled whole and processed, nothing counted as lost.
TEST_CASE("clean run: every frame complete and processed") {
    const Recording& rec = baseline();
    const Run& r = clean_run();
    check_every_frame_whole(rec, r);
    CHECK(r.counters.late_packets == 0);
    CHECK(r.unknown_frames == 0);
    const eval::Metrics m = score_on(rec, r, all_frames(rec));
    INFO(eval::metrics_text(m));
    CHECK(m.gt_visible > 0);
    CHECK(m.tp > 0);  // the pipeline tracks the person: a meaningful reference
}

// 5 % of packets lost at random: each lost packet is exactly 16 lost columns in an emitted
// scan, no frame is dropped, and tracking quality is unchanged.
TEST_CASE("fault: 5 % random packet loss") {
    const Recording& rec = baseline();
    std::mt19937 rng(5);
    std::bernoulli_distribution lose(0.05);
    std::vector<Packet> faulted;
    uint64_t lost = 0;
    for (const Packet& p : rec.packets) {
        // The last frame is spared: a capture ending inside a scan is not a loss but an end.
        if (p.frame < rec.frames - 1 && lose(rng)) {
            ++lost;
            continue;
        }
        faulted.push_back(p);
    }
    const Run r = run(rec, faulted);
    const std::set<int> touched = touched_frames(rec.packets, faulted);
    CHECK(r.processed.size() == size_t(rec.frames));
    CHECK(r.counters.lost_columns ==
          lost * uint64_t(rec.info.columns_per_packet));  // counts exactly what was dropped
    CHECK(r.counters.incomplete_scans == touched.size());
    CHECK(r.counters.late_packets == 0);
    // Loss touches almost every frame, so "clean parts" would be nearly empty: compare the whole
    // run instead, which is the stricter test.
    compare_on_all_frames(rec, r);
}

// Neighbouring packets swapped (20 % of pairs), including across frame boundaries: the
// batcher's reorder window puts every column back, so the scans are the clean ones.
TEST_CASE("fault: reordered packets (neighbours swapped)") {
    const Recording& rec = baseline();
    std::mt19937 rng(7);
    std::bernoulli_distribution swap(0.2);
    std::vector<Packet> faulted = rec.packets;
    int boundary_swaps = 0;
    for (size_t i = 0; i + 1 < faulted.size(); ++i)
        if (swap(rng)) {
            boundary_swaps += faulted[i].frame != faulted[i + 1].frame;
            std::swap(faulted[i], faulted[i + 1]);
            ++i;
        }
    REQUIRE(boundary_swaps > 0);  // the hard case is exercised
    const Run r = run(rec, faulted);
    check_every_frame_whole(rec, r);
    CHECK(r.counters.late_packets == 0);
    compare_on_all_frames(rec, r);
}

// 10 % of packets sent twice: a duplicate either rewrites the same columns or arrives after
// its scan went out and is counted late; no column is lost, no frame is doubled.
TEST_CASE("fault: duplicated packets") {
    const Recording& rec = baseline();
    std::mt19937 rng(11);
    std::bernoulli_distribution dup(0.1);
    std::vector<Packet> faulted;
    uint64_t dups = 0;
    for (const Packet& p : rec.packets) {
        faulted.push_back(p);
        if (dup(rng)) {
            faulted.push_back(p);
            ++dups;
        }
    }
    const Run r = run(rec, faulted);
    check_every_frame_whole(rec, r);
    CHECK(r.counters.packets + r.counters.late_packets == faulted.size());
    CHECK(r.counters.late_packets <= dups);
    compare_on_all_frames(rec, r);
}

// One second with no packet at all (mid-run): the frames inside are gone, the two at its edges
// are emitted incomplete, the frame ids jumped over are counted, tracking recovers.
TEST_CASE("fault: 1 s burst loss") {
    const Recording& rec = baseline();
    const uint64_t t0 = rec.packets.front().time_ns + uint64_t(7.05e9);  // mid-frame 70
    const uint64_t t1 = t0 + 1000000000ull;
    std::vector<Packet> faulted;
    for (const Packet& p : rec.packets)
        if (p.time_ns < t0 || p.time_ns >= t1) faulted.push_back(p);
    const Run r = run(rec, faulted);
    const std::set<int> touched = touched_frames(rec.packets, faulted);
    CHECK(touched.size() == 11);  // 9 whole frames and the partial ones at both edges
    CHECK(r.processed.size() == size_t(rec.frames) - 9);
    CHECK(r.counters.incomplete_scans == 2);
    CHECK(r.counters.missed_frames == 9);
    CHECK(r.counters.late_packets == 0);
    compare_on_clean_parts(rec, r, touched);
}

// The sensor restarts at frame 100 (new init_id, frame ids start over at 0, as the sensor
// does after a reboot), with the FW 2.x profile whose packets carry the init_id: the batcher
// counts the restart, the pipeline is reset like the daemon does, and tracking recovers.
TEST_CASE("fault: sensor restart (init_id change, frame_id reset)") {
    const int restart = 100;
    auto rng19 = [](sim::Scenario& s) { s.sensor.profile = "RNG19_RFL8_SIG16_NIR16"; };
    static const Recording rec = record("baseline", kFrames, rng19);
    const Recording after = record(
        "baseline", kFrames,
        [&](sim::Scenario& s) {
            rng19(s);
            s.sensor.init_id += 1;
            s.sensor.frame_id_start = -restart;
        },
        [&] {
            std::set<int> s;
            for (int i = restart; i < kFrames; ++i) s.insert(i);
            return s;
        }());
    std::vector<Packet> faulted;
    for (const Packet& p : rec.packets)
        if (p.frame < restart) faulted.push_back(p);
    faulted.insert(faulted.end(), after.packets.begin(), after.packets.end());
    const Run clean = run(rec, rec.packets);
    const Run r = run(rec, faulted);
    CHECK(r.counters.init_id_changes == 1);
    CHECK(r.pipeline_resets == 1);
    CHECK(r.processed.size() == size_t(rec.frames));  // no frame lost across the restart
    CHECK(r.counters.late_packets == 0);
    CHECK(r.unknown_frames == 0);
    const std::set<int> keep = clean_parts(rec, {restart}, kRecovery);
    require_within_two_points(score_on(rec, clean, keep), score_on(rec, r, keep));
}

// The same restart with LEGACY packets, which carry no init_id: only the frame_id reset shows
// it. The batcher must take a frame id far behind the last scan as a restart, not as ~3000 s
// of late packets.
TEST_CASE("fault: sensor restart with LEGACY packets (frame_id reset only)") {
    const Recording& rec = baseline();
    const int restart = 100;
    const Recording after = record(
        "baseline", kFrames, [&](sim::Scenario& s) { s.sensor.frame_id_start = -restart; },
        [&] {
            std::set<int> s;
            for (int i = restart; i < kFrames; ++i) s.insert(i);
            return s;
        }());
    std::vector<Packet> faulted;
    for (const Packet& p : rec.packets)
        if (p.frame < restart) faulted.push_back(p);
    faulted.insert(faulted.end(), after.packets.begin(), after.packets.end());
    const Run r = run(rec, faulted);
    CHECK(r.counters.frame_id_resets == 1);
    CHECK(r.pipeline_resets == 1);
    CHECK(r.processed.size() == size_t(rec.frames));
    CHECK(r.counters.late_packets == 0);
    compare_on_clean_parts(rec, r, {restart});
}

// The sensor goes silent for 10 s (frames 50..149 never arrive: the sensor kept scanning, the
// network was cut) and comes back: the gap is counted as missed frames, nothing is late, and
// tracking after the gap matches the clean run's.
TEST_CASE("fault: sensor silent for 10 s, then back") {
    const Recording& rec = baseline();
    const int from = 50, to = 150;
    std::vector<Packet> faulted;
    for (const Packet& p : rec.packets)
        if (p.frame < from || p.frame >= to) faulted.push_back(p);
    const Run r = run(rec, faulted);
    std::set<int> touched;
    for (int i = from; i < to; ++i) touched.insert(i);
    CHECK(r.processed.size() == size_t(rec.frames - (to - from)));
    CHECK(r.counters.missed_frames == uint64_t(to - from));
    CHECK(r.counters.complete_scans == uint64_t(rec.frames - (to - from)));
    CHECK(r.counters.late_packets == 0);
    compare_on_clean_parts(rec, r, touched);
}
