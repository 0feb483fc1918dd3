// Persons walk into view; a background surface revealed after start-up (a wall a person hid
// while the model was built) appears where it is and stays there. Tracks born once the model is
// ready that never leave their birthplace are taken for such surfaces.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "persontrack/perception/params.h"
#include "persontrack/perception/tracker.h"

namespace persontrack::perception {

struct TrackOrigin {
    Eigen::Vector2f at{0, 0};  // ground-plane centre when first seen
    float excursion = 0;       // m, farthest the track has been from it
    bool born_ready = false;   // first seen once the background model was complete
    // A static thing seen in fragments (a plant on a tilted 128-channel view) has a centroid
    // that jumps by 0.3-0.5 m scan to scan around a fixed place; a person who walks moves it
    // for good. "Unmoved" for absorption compares the centre smoothed over
    // bp.unmoved_smoothing_s against the mean of the first such span.
    Eigen::Vector2f settled_at{0, 0};  // mean centre over the first smoothing span
    Eigen::Vector2f smoothed{0, 0};    // centre, exponentially smoothed
    int samples = 0;                   // scans followed
    float settled_excursion = 0;       // m, farthest `smoothed` has been from `settled_at`
};

// Follows every track's excursion from where it was first seen (origins, by Track::birth_id, is
// the state kept between scans) and returns the tracks born after the model was ready that
// stayed within bp.unmoved_radius for bp.absorb_unmoved_track_s seconds (smoothed; see
// TrackOrigin), and those seen since start-up that did so for bp.absorb_startup_unmoved_s.
std::vector<uint32_t> unmoved_tracks(const std::vector<Track>& tracks, bool model_ready,
                                     const BackgroundParams& bp, float frame_period_s,
                                     std::unordered_map<uint32_t, TrackOrigin>& origins);

}  // namespace persontrack::perception
