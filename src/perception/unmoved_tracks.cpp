// Tracks that never moved since they appeared.
#include "persontrack/perception/unmoved_tracks.h"

#include <algorithm>

namespace persontrack::perception {

namespace {

// Follows the raw and the smoothed excursion of one track's ground-plane centre.
void follow(TrackOrigin& o, const Eigen::Vector2f& c, const BackgroundParams& bp,
            float frame_period_s) {
    o.excursion = std::max(o.excursion, (c - o.at).norm());
    const float scans = frame_period_s > 0 ? bp.unmoved_smoothing_s / frame_period_s : 0.f;
    const int span = std::clamp(int(scans + 0.5f), 1, 1000);
    ++o.samples;
    if (o.samples == 1) o.settled_at = o.smoothed = c;
    if (o.samples <= span) o.settled_at += (c - o.settled_at) / float(o.samples);
    o.smoothed += (c - o.smoothed) / float(std::min(o.samples, span));
    if (o.samples >= span)
        o.settled_excursion = std::max(o.settled_excursion, (o.smoothed - o.settled_at).norm());
}

// Within unmoved_radius for `limit` s; or, smoothed, for two smoothing spans longer (the
// smoothed centre of a slow walker lags behind: it must have left before then), and never a
// raw jump of twice the radius.
bool stayed(const TrackOrigin& o, const BackgroundParams& bp, float age_s, float limit) {
    const float r = bp.unmoved_radius;
    if (o.excursion <= r) return age_s >= limit;
    return o.settled_excursion <= r && o.excursion <= 2 * r &&
           age_s >= limit + 2 * bp.unmoved_smoothing_s;
}

}  // namespace

std::vector<uint32_t> unmoved_tracks(const std::vector<Track>& tracks, bool model_ready,
                                     const BackgroundParams& bp, float frame_period_s,
                                     std::unordered_map<uint32_t, TrackOrigin>& origins) {
    std::vector<uint32_t> unmoved;
    std::unordered_map<uint32_t, TrackOrigin> live;  // forget the origins of deleted tracks
    for (const Track& t : tracks) {
        const auto it = origins.find(t.birth_id);
        TrackOrigin o =
            it != origins.end() ? it->second : TrackOrigin{t.centre.head<2>(), 0.f, model_ready};
        follow(o, t.centre.head<2>(), bp, frame_period_s);
        // Born later: a revealed surface; seen since start-up: a thing a person's size.
        const float limit = o.born_ready ? bp.absorb_unmoved_track_s : bp.absorb_startup_unmoved_s;
        if (limit > 0 && stayed(o, bp, float(t.scans) * frame_period_s, limit))
            unmoved.push_back(t.id);
        live.emplace(t.birth_id, o);
    }
    origins.swap(live);
    return unmoved;
}

}  // namespace persontrack::perception
