// Classification by three weighted weak voters (thesis 4.4): shape, normals, shadow.
#pragma once

#include <limits>
#include <vector>

#include "persontrack/perception/params.h"
#include "persontrack/perception/segmentation.h"
#include "persontrack/perception/supervoxel.h"

namespace persontrack::perception {

// Where the floor is, so a person can be required to stand on it.
struct GroundContext {
    float floor_z = std::numeric_limits<float>::quiet_NaN();  // sensor frame, NaN if unknown
    float lowest_elevation = -0.4f;  // rad, lowest beam: nearer floor is out of view
    float highest_elevation = 0.4f;  // rad, highest beam
    float beam_step = 0.03f;         // rad, mean gap between beams
    int rows = 0;  // image height: an object in the first or last row is cut off (0 = unknown)
    // A tilted sensor's lowest beam, level frame: elevation (rad) per azimuth bin of 2 pi / size
    // from -pi; empty for a level sensor (lowest_elevation everywhere).
    std::vector<float> lowest_elevation_by_az;
    std::vector<float> highest_elevation_by_az;  // the same for the highest beam
    float lowest_elevation_at(float azimuth) const;
    float highest_elevation_at(float azimuth) const;
};

// Shape (4.4.2), always votes: +1 if height, width and length fit a person (and, if the floor is
// known, the object reaches down to it), else -1.
int shape_vote(const Object& obj, const ClassifierParams& p, const GroundContext& ground = {});

// The height a person cut off by the field of view must show: the band between the lowest and
// highest beam at the object's range that a person of p.min_height standing on the floor fills,
// within [p.min_height_visible, min(p.min_height, p.min_height_clipped)] (issue 14).
float clipped_min_height(const Object& obj, const ClassifierParams& p, const GroundContext& g);

// Normals (4.4.3): -1 if the mean |n_x| or |n_y| share of the object's voxel normals exceeds
// p.normals_share (a wall), else 0. `share` receives the larger of the two shares.
int normals_vote(const Object& obj, const VoxelSet& set, const ClassifierParams& p, float* share,
                 float* plane_rms = nullptr);

// Shadow (4.4.4): -1 if `obj` lies in the occlusion line of `occluder` (behind it and mostly
// inside its angular span), else 0.
bool in_shadow_of(const Object& obj, const Object& occluder, const ClassifierParams& p);

// Runs the voters on every object, records the votes, and sets Object::person iff the weighted
// person votes outnumber the background votes. Occluders for the shadow voter are the objects
// that the other voters leave as persons when `occluders_must_be_persons` (full-scan case),
// otherwise every moving object.
void classify(std::vector<Object>& objects, const VoxelSet& set, const ClassifierParams& p,
              bool occluders_must_be_persons, const GroundContext& ground = {});

}  // namespace persontrack::perception
