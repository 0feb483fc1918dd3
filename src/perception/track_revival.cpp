// Re-identification by place and height of persons who left the view and came back.
#include "persontrack/perception/track_revival.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace persontrack::perception {

namespace {
constexpr float kWalkedM = 0.3f;  // a kept centre this far from the last one: it walked

bool expired(const LostTrack& l, int scan, float frame_period_s, const TrackerParams& p) {
    return float(scan - l.scan) * frame_period_s > p.revive_s;
}
}  // namespace

float kept_height(const Track& t) {
    if (t.history.empty()) return t.dims.z();
    float sum = 0;
    for (const TrackRecord& r : t.history) sum += r.dims.z();
    return sum / float(t.history.size());
}

bool walked(const Track& t) {
    for (const TrackRecord& r : t.history)
        if ((r.centre - t.centre).head<2>().norm() >= kWalkedM) return true;
    return false;
}

std::vector<Revival> revivals(const std::vector<LostTrack>& lost, const std::vector<Track>& tracks,
                              const std::vector<size_t>& confirmed_now, int scan,
                              float frame_period_s, const TrackerParams& p) {
    if (p.revive_s <= 0) return {};
    std::vector<std::pair<float, Revival>> fits;
    for (size_t ti : confirmed_now) {
        const Track& t = tracks[ti];
        if (t.history.empty()) continue;
        const Eigen::Vector2f first_seen = t.history.front().centre.head<2>();
        const float height = kept_height(t);
        for (size_t li = 0; li < lost.size(); ++li) {
            const LostTrack& l = lost[li];
            const float d = (l.at - first_seen).norm();
            // A hidden person walks on: the longer unseen, the farther (a deleted one left).
            const float unseen_s = float(scan - l.seen) * frame_period_s;
            const float reach = l.live ? std::max(p.revive_radius_m, p.revive_speed_mps * unseen_s)
                                       : p.revive_radius_m;
            if (expired(l, scan, frame_period_s, p) || d > reach) continue;
            if (p.revive_height_m > 0 && std::abs(l.height - height) > p.revive_height_m) continue;
            fits.push_back({d, Revival{ti, li}});
        }
    }
    std::sort(fits.begin(), fits.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<Revival> out;
    std::vector<char> track_used(tracks.size(), 0), lost_used(lost.size(), 0);
    for (const auto& [d, r] : fits) {
        if (track_used[r.track] || lost_used[r.lost]) continue;
        track_used[r.track] = lost_used[r.lost] = 1;
        out.push_back(r);
    }
    return out;
}

void forget_lost(std::vector<LostTrack>& lost, int scan, float frame_period_s,
                 const TrackerParams& p) {
    lost.erase(
        std::remove_if(lost.begin(), lost.end(),
                       [&](const LostTrack& l) { return expired(l, scan, frame_period_s, p); }),
        lost.end());
}

}  // namespace persontrack::perception
