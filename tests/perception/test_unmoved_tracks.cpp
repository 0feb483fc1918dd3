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
