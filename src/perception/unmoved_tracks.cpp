// Tracks that never moved since they appeared.
#include "persontrack/perception/unmoved_tracks.h"

#include <algorithm>

namespace persontrack::perception {

std::vector<uint32_t> unmoved_tracks(const std::vector<Track>& tracks, bool model_ready,
                                     const BackgroundParams& bp, float frame_period_s,
                                     std::unordered_map<uint32_t, TrackOrigin>& origins) {
    std::vector<uint32_t> unmoved;
    std::unordered_map<uint32_t, TrackOrigin> live;  // forget the origins of deleted tracks
    for (const Track& t : tracks) {
        const auto it = origins.find(t.birth_id);
        TrackOrigin o =
            it != origins.end() ? it->second : TrackOrigin{t.centre.head<2>(), 0.f, model_ready};
        o.excursion = std::max(o.excursion, (t.centre.head<2>() - o.at).norm());
        // Born later: a revealed surface; seen since start-up: a thing a person's size.
        const float limit = o.born_ready ? bp.absorb_unmoved_track_s : bp.absorb_startup_unmoved_s;
        if (limit > 0 && o.excursion <= bp.unmoved_radius &&
            float(t.scans) * frame_period_s >= limit)
            unmoved.push_back(t.id);
        live.emplace(t.birth_id, o);
    }
    origins.swap(live);
    return unmoved;
}

}  // namespace persontrack::perception
