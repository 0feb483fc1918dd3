// Persons walking side by side chain into one object (their voxels touch); their heads do not
// touch. An object wider than one person is split into one object per head.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "persontrack/perception/params.h"
#include "persontrack/perception/scan_points.h"
#include "persontrack/perception/segmentation.h"
#include "persontrack/perception/supervoxel.h"

namespace persontrack::perception {

// Ground-plane positions of the object's heads: local maxima of its top-height map (0.1 m
// cells) within p.split_head_band of its top, at least p.split_head_separation apart, each
// separated from the others by a dip of p.split_head_dip in the top heights between them.
std::vector<Eigen::Vector2f> find_heads(const ScanPoints& scan, const VoxelSet& set,
                                        const Object& obj, const SegmentationParams& p);

// Every object wider than p.split_min_width with two or more heads becomes one object per head,
// each voxel going to the nearest head in the ground plane. Objects keep their order otherwise.
void split_by_heads(const ScanPoints& scan, const VoxelSet& set, const SegmentationParams& p,
                    std::vector<Object>& objects);

// An object wider than p.split_min_width holding the predicted centres of two or more tracks
// (two persons crossing, merged for a scan) becomes one object per centre, voxels to the nearest.
void split_by_tracks(const ScanPoints& scan, const VoxelSet& set, const SegmentationParams& p,
                     const std::vector<Eigen::Vector3f>& predicted, std::vector<Object>& objects);

}  // namespace persontrack::perception
