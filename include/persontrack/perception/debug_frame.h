// The optional per-scan detail (PipelineParams::debug): objects, their voxels and votes, and a
// label per point, for `replay --objects` and `render --labels`.
#pragma once

#include <cstdint>
#include <vector>

#include "persontrack/perception/frame_result.h"
#include "persontrack/perception/scan_points.h"
#include "persontrack/perception/segmentation.h"
#include "persontrack/perception/supervoxel.h"

namespace persontrack::perception {

// moving: per-pixel flags of the points voxelized this scan, empty when the whole scan was (the
// creation scan). object_track: per object, its track id or 0.
void fill_debug(const ScanPoints& scan, const std::vector<uint8_t>& moving, const VoxelSet& voxels,
                const std::vector<Object>& objects, const std::vector<uint32_t>& object_track,
                DebugFrame& d);

}  // namespace persontrack::perception
