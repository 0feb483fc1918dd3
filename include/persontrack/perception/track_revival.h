// A person who leaves the view (a doorway, a long occlusion) and comes back where they left is
// the same person: a track confirmed near where a lost track was last seen, soon enough and of
// the same height, continues that track's id instead of starting a new one.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "persontrack/perception/params.h"
#include "persontrack/perception/tracker.h"

namespace persontrack::perception {

// Mean object height over the kept states: one scan's height is too noisy to tell persons apart.
float kept_height(const Track& t);

// Whether the track moved over its kept states: a surface taken for a person never does, and
// only persons who walked are worth reviving.
bool walked(const Track& t);

struct Revival {
    size_t track = 0;  // index in the tracks
    size_t lost = 0;   // index in the lost tracks
};

// Which just-confirmed tracks (indices in `tracks`) continue which lost tracks: a pair fits when
// the track was lost within p.revive_s, last seen within p.revive_radius_m of where the new one
// was first seen, with mean heights within p.revive_height_m. Nearest pairs first, each track
// in one pair at most. None when p.revive_s is 0.
std::vector<Revival> revivals(const std::vector<LostTrack>& lost, const std::vector<Track>& tracks,
                              const std::vector<size_t>& confirmed_now, int scan,
                              float frame_period_s, const TrackerParams& p);

// Forgets lost tracks older than p.revive_s.
void forget_lost(std::vector<LostTrack>& lost, int scan, float frame_period_s,
                 const TrackerParams& p);

}  // namespace persontrack::perception
