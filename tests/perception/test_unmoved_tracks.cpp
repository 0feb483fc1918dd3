// Tracks that appear after start-up and never move are taken for revealed surfaces.
#include <catch2/catch.hpp>

#include "persontrack/perception/unmoved_tracks.h"

using namespace persontrack::perception;

namespace {
Track track_at(uint32_t id, float x, float y, int scans) {
    Track t;
    t.id = t.birth_id = id;
    t.confirmed = true;
    t.centre = Eigen::Vector3f(x, y, 0.f);
    t.scans = scans;
    return t;
}
}  // namespace

TEST_CASE("only a track born after start-up that stays put for the set time is unmoved",
          "[perception][background]") {
    // Three tracks over 4 s at 10 Hz: #1 appears after the model is ready and stands still (a
    // wall a person hid at start-up), #2 appears then too but walks 1 m, #3 stood there since
    // the model was built (the standing person of standing-start): only #1 is returned, and
    // only once it has been there 3 s.
    BackgroundParams bp;
    bp.absorb_unmoved_track_s = 3.0f;  // seconds at 10 Hz: 30 scans
    std::unordered_map<uint32_t, TrackOrigin> origins;
    std::vector<Track> tracks = {track_at(3, 2.f, 2.f, 1)};
    unmoved_tracks(tracks, /*model_ready=*/false, bp, 0.1f, origins);  // #3 seen while building
    tracks.push_back(track_at(1, 5.f, 1.f, 0));
    tracks.push_back(track_at(2, 4.f, -1.f, 0));
    for (int scan = 1; scan <= 40; ++scan) {
        for (Track& t : tracks) ++t.scans;
        tracks[1].centre.x() = 5.f + 0.005f * float(scan % 5);  // jitter well within 0.3 m
        tracks[2].centre.x() = 4.f + 0.025f * float(scan);      // walks 1 m
        const auto ids = unmoved_tracks(tracks, /*model_ready=*/true, bp, 0.1f, origins);
        INFO("scan " << scan);
        if (scan < 30) {
            CHECK(ids.empty());
        } else {
            REQUIRE(ids.size() == 1);
            CHECK(ids[0] == 1u);
        }
    }
    bp.absorb_unmoved_track_s = 0;  // the paper preset never does this
    CHECK(unmoved_tracks(tracks, true, bp, 0.1f, origins).empty());
}

TEST_CASE("a static thing seen in fragments is unmoved, a slow walker is not",
          "[perception][background]") {
    // Seed 7 of the tuning half (OS-0-128 pitched 20 degrees, 20 Hz): a 1.1 m plant 3 m ahead
    // is segmented into changing fragments, so its track's centre jumps 0.3-0.46 m around a
    // fixed place scan to scan and the raw excursion never stays within unmoved_radius (0.3 m):
    // four such tracks stayed confirmed for the whole 25 s. #1 jumps between three fragment
    // centres 0.35-0.4 m apart (in an irregular order); #2 strolls at 0.3 m/s, the generator's
    // slowest walker. Smoothed over 0.75 s, #1 is returned once it has been there 2 s plus two
    // smoothing spans (the smoothed centre lags behind a walker) and #2
    // never; with the raw centre (unmoved_smoothing_s 0) #1 is never returned: the case the
    // smoothing exists for.
    const float dt = 0.05f;  // 20 Hz
    const Eigen::Vector2f fragments[3] = {{3.f, 3.f}, {3.35f, 3.1f}, {3.1f, 3.4f}};
    auto run = [&](float smoothing_s, std::vector<int>& returned_at) {
        BackgroundParams bp;
        bp.unmoved_smoothing_s = smoothing_s;
        std::unordered_map<uint32_t, TrackOrigin> origins;
        std::vector<Track> tracks = {track_at(1, 3.f, 3.f, 0), track_at(2, 6.f, 0.f, 0)};
        uint32_t lcg = 7;
        for (int scan = 1; scan <= 200; ++scan) {
            lcg = lcg * 1103515245u + 12345u;
            const Eigen::Vector2f& f = fragments[(lcg >> 16) % 3];
            tracks[0].centre.head<2>() = f;
            tracks[1].centre.x() = 6.f + 0.3f * dt * float(scan);
            for (Track& t : tracks) ++t.scans;
            for (uint32_t id : unmoved_tracks(tracks, /*model_ready=*/true, bp, dt, origins))
                returned_at.push_back(int(id) * 1000 + scan);
        }
    };
    std::vector<int> smoothed, raw;
    run(0.75f, smoothed);
    run(0.f, raw);
    REQUIRE_FALSE(smoothed.empty());
    CHECK(smoothed.front() == 1000 + 70);         // 2 s (the limit) + 2 x 0.75 s at 20 Hz
    for (int r : smoothed) CHECK(r / 1000 == 1);  // never the walker
    CHECK(raw.empty());
}
