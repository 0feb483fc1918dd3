// What must stay out of the background model around a person (thesis 4.2.1): a background voxel
// makes static every return within radius_factor * r (rho) of its centre (Alg. 2), so keeping only
// the person's own voxels out still lets the floor under it, and its lowest fragments that were
// taken for ground, swallow the lower legs.
#pragma once

#include <vector>

#include "persontrack/perception/segmentation.h"
#include "persontrack/perception/supervoxel.h"

namespace persontrack::perception {

// Flags (keep_out[i] = 1) every voxel of `set` whose centre lies in a person's column: the
// object's ground-plane bounds, from below the floor up to its top. Ground voxels are flagged
// within `rho` of that column too, so no floor voxel's neighbourhood reaches the person.
// `persons` indexes `objects`; keep_out is sized to set.voxels.
void keep_out_person_columns(const VoxelSet& set, const std::vector<Object>& objects,
                             const std::vector<int>& persons, float rho,
                             std::vector<char>& keep_out);

}  // namespace persontrack::perception
