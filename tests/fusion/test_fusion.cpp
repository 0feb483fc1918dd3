// The fusion core on sensor frames made here (two or three sensors, known people): one fused
// track per person seen twice, the global id kept through a handover, two people side by side
// kept apart, a silent sensor's tracks ended while the others go on, clocks that differ.
#include <catch2/catch.hpp>
#include <cmath>

#include "persontrack/fusion/fused_json.h"
#include "persontrack/fusion/fusion.h"

namespace fu = persontrack::fusion;

namespace {

struct Seen {
    int64_t id;
    double x, y, vx, vy;
};

fu::SensorVersion site_version(const std::string& sn) {
    fu::SensorVersion v;
    v.serial = sn;
    v.frame = "site";
    return v;
}

fu::SensorFrame frame_of(uint32_t fid, uint64_t sensor_ns, const std::vector<Seen>& seen) {
    fu::SensorFrame f;
    f.frame_id = fid;
    f.sensor_time_ns = sensor_ns;
    for (const auto& s : seen) {
        fu::SensorTrack t;
        t.id = s.id, t.x = s.x, t.y = s.y, t.vx = s.vx, t.vy = s.vy, t.points = 80;
        t.width = 0.5, t.length = 0.4, t.height = 1.7;
        f.tracks.push_back(t);
    }
    return f;
}

std::vector<const fu::FusedTrack*> confirmed(const fu::FusedFrame& fr) {
    std::vector<const fu::FusedTrack*> out;
    for (const auto& t : fr.tracks)
        if (t.confirmed) out.push_back(&t);
    return out;
}

// A walks x 0..12 m at 1.2 m/s; sensor A sees x < 8, sensor B x > 6 (each with its own ids,
// noise of a few cm and its own clock); returns every cycle's frame.
std::vector<fu::FusedFrame> handover(fu::Fusion& f, bool stop_b_at_end) {
    on_version(f, "pt/A", site_version("A"), 0);
    on_version(f, "pt/B", site_version("B"), 0);
    std::vector<fu::FusedFrame> out;
    for (int k = 0; k < 100; ++k) {
        const double t = 1.0 + k * 0.1, x = 0.5 + 1.2 * (k * 0.1);
        const double noise = 0.03 * std::sin(k * 1.7);
        std::vector<Seen> a, b;
        if (x < 8) a.push_back({7, x + noise, 2.0, 1.2, 0});
        if (x > 6) b.push_back({300, x - noise, 2.05, 1.2, 0});
        on_tracks(f, "pt/A", frame_of(uint32_t(k), 100000000000ull + uint64_t(k) * 100000000ull, a),
                  t + 0.004);
        if (!(stop_b_at_end && k > 90))
            on_tracks(f, "pt/B",
                      frame_of(uint32_t(5000 + k), 7000000000ull + uint64_t(k) * 100000000ull, b),
                      t + 0.011);
        if (cycle_ready(f, t + 0.012)) out.push_back(fuse(f, t + 0.012));
    }
    return out;
}

}  // namespace

TEST_CASE("fusion: a person walking from one view into the next is one track with one id",
          "[fusion]") {
    // Proves association across sensors: while both see the person there is one confirmed
    // fused track with both sources, and its id is the same before, during and after the
    // handover (no duplicate, no id switch).
    fu::Fusion f = fu::make_fusion({});
    const auto frames = handover(f, false);
    REQUIRE(frames.size() >= 95);
    std::set<int64_t> ids;
    bool both = false;
    for (const auto& fr : frames) {
        const auto c = confirmed(fr);
        REQUIRE(c.size() == 1);
        ids.insert(c[0]->id);
        both = both || c[0]->sources == std::vector<std::string>{"A", "B"};
    }
    CHECK(ids.size() == 1);
    CHECK(both);
    CHECK(confirmed(frames.back())[0]->sources == std::vector<std::string>{"B"});
    CHECK(confirmed(frames.back())[0]->x == Approx(0.5 + 1.2 * 9.9).margin(0.15));
}

TEST_CASE("fusion: two people side by side seen by two sensors stay two tracks", "[fusion]") {
    // Proves the one-track-per-sensor rule: two people 0.7 m apart walking together, each
    // seen by both sensors, are two fused tracks for the whole walk, never merged.
    fu::Fusion f = fu::make_fusion({});
    on_version(f, "a", site_version("A"), 0);
    on_version(f, "b", site_version("B"), 0);
    for (int k = 0; k < 60; ++k) {
        const double t = k * 0.1, x = 2 + 1.0 * t;
        on_tracks(f, "a",
                  frame_of(uint32_t(k), uint64_t(k) * 100000000ull,
                           {{1, x, 2.0, 1, 0}, {2, x + 0.02, 2.7, 1, 0}}),
                  t);
        on_tracks(f, "b",
                  frame_of(uint32_t(k), uint64_t(k) * 100000000ull,
                           {{11, x - 0.05, 2.05, 1, 0}, {12, x, 2.72, 1, 0}}),
                  t + 0.005);
        REQUIRE(cycle_ready(f, t + 0.006));
        const auto fr = fuse(f, t + 0.006);
        REQUIRE(confirmed(fr).size() == 2);
        for (const auto* c : confirmed(fr)) CHECK(c->sources.size() == 2);
    }
    CHECK(f.next_id == 3);  // two ids in all
}

TEST_CASE("fusion: a sensor that stops sending is reported, its tracks end, fusion goes on",
          "[fusion]") {
    // Proves the silence rule: with B silent for silence_s, check_silence names B once and
    // cuts its links; the person only B saw coasts, then ends after coast_s; STATUS lists B in
    // sensors_gone; A's person stays confirmed throughout.
    fu::FuseParams p;
    fu::Fusion f = fu::make_fusion(p);
    on_version(f, "a", site_version("A"), 0);
    on_version(f, "b", site_version("B"), 0);
    std::vector<std::string> gone;
    double last_b_seen_ok = -1;
    for (int k = 0; k < 60; ++k) {
        const double t = k * 0.1;
        on_tracks(f, "a", frame_of(uint32_t(k), uint64_t(k) * 100000000ull, {{1, 2, 2, 0, 0}}), t);
        if (k < 20)
            on_tracks(f, "b", frame_of(uint32_t(k), uint64_t(k) * 100000000ull, {{5, 9, 2, 0, 0}}),
                      t + 0.002);
        for (const auto& g : check_silence(f, t + 0.003)) gone.push_back(g);
        if (!cycle_ready(f, t + 0.07)) continue;
        const auto fr = fuse(f, t + 0.07);
        bool a_ok = false, b_seen = false;
        for (const auto* c : confirmed(fr)) {
            a_ok =
                a_ok || (c->sources == std::vector<std::string>{"A"} && std::abs(c->x - 2) < 0.1);
            b_seen = b_seen || std::abs(c->x - 9) < 0.5;
        }
        CHECK(a_ok);
        if (b_seen) last_b_seen_ok = t;
        bool listed = false;
        for (const auto& c : fr.tracks) listed = listed || std::abs(c.x - 9) < 0.5;
        if (t > 1.9 + p.silence_s + p.coast_s + 0.3) CHECK_FALSE(listed);  // ended, not kept
    }
    REQUIRE(gone == std::vector<std::string>{"b"});
    CHECK(last_b_seen_ok <= 1.9 + p.max_age_s);  // its last frame is not used past max_age_s
    const std::string status = fu::fused_status_line(f, {}, 0, 6.0);
    CHECK(status.find("\"sensors_gone\":[\"B\"]") != std::string::npos);
}

TEST_CASE("fusion: sensor clocks far apart are aligned by the receive-time offset", "[fusion]") {
    // Proves time alignment: A's clock reads 100 s, B's 7000 s for the same instant and B's
    // lines arrive 40 ms late; a person walking at 1.5 m/s seen by both is one track whose
    // position is predicted to the cycle's time (within 10 cm of the truth).
    fu::Fusion f = fu::make_fusion({});
    on_version(f, "a", site_version("A"), 0);
    on_version(f, "b", site_version("B"), 0);
    for (int k = 0; k < 40; ++k) {
        const double t = k * 0.1, x = 1 + 1.5 * t;
        const double late = k % 3 == 0 ? 0.0 : 0.04;  // jitter: some lines come at once
        on_tracks(f, "a",
                  frame_of(uint32_t(k), 100000000000ull + uint64_t(k) * 100000000ull,
                           {{1, x, 2, 1.5, 0}}),
                  t);
        on_tracks(f, "b",
                  frame_of(uint32_t(k), 7000000000000ull + uint64_t(k) * 100000000ull,
                           {{9, x, 2, 1.5, 0}}),
                  t + late);
        const double now = t + late + 0.001;
        REQUIRE(cycle_ready(f, now));
        const auto fr = fuse(f, now);
        REQUIRE(confirmed(fr).size() == 1);
        CHECK(confirmed(fr)[0]->x == Approx(1 + 1.5 * now).margin(0.1));
    }
}
