// Fused tracks against a site truth (tools/scenarios-multi/README.md): a fused TRACKS line
// names, under `inputs`, each sensor's frame it used; the site truth names each sensor's frame
// id of every site frame. The line is scored against the newest site frame among its inputs.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "persontrack/eval/frames.h"

namespace persontrack::eval {

// (serial, the sensor's frame id) -> site frame id.
using SiteIndex = std::map<std::pair<std::string, uint32_t>, uint32_t>;

// Empty when the file is no site truth (no "sensors" in its lines).
SiteIndex read_site_index(const std::string& truth_path);
// The TRACKS lines of a fused stream given the site frame id of their inputs, in place; lines
// whose inputs name no site frame get one no truth has. False when the file is not fused
// (no TRACKS line has `inputs`).
bool map_fused_frames(const std::string& tracks_path, const SiteIndex& index,
                      std::vector<TrackFrame>& tracks);

}  // namespace persontrack::eval
