// Segmentation by chaining super-voxels (thesis 4.3, eqs. 4.1-4.3); chains sharing links merge.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "persontrack/perception/frame_result.h"
#include "persontrack/perception/params.h"
#include "persontrack/perception/scan_geometry.h"
#include "persontrack/perception/scan_points.h"
#include "persontrack/perception/supervoxel.h"

namespace persontrack::perception {

// A segmented object: its voxels, extent and the classifier's verdict.
struct Object {
    std::vector<int> voxels;  // indices into the VoxelSet
    int points = 0;
    Eigen::Vector3f centroid{0, 0, 0};  // mean of its points
    Eigen::Vector3f min{0, 0, 0}, max{0, 0, 0};
    float width = 0, length = 0, height = 0;  // oriented: width >= length on the ground plane
    float range_min = 0, range_max = 0;       // from the sensor, m
    float az_centre = 0, az_half = 0;         // azimuth span, rad
    float el_min = 0, el_max = 0;             // elevation span, rad
    int row_min = 0, row_max = 0;             // image rows spanned (0 = highest beam)
    Votes votes;
    bool person = false;
};

// Links voxels (principal V_p, secondary V_n) when, per axis, |V_pC - V_nC| <= w_D (mean of their
// dimensions plus a beam-gap allowance), |V_pI - V_nI| <= 3 sqrt(w_I), |V_pR - V_nR| <= 3
// sqrt(w_R); linked components (union-find) are the objects. Ground voxels are skipped.
void segment(const VoxelSet& set, const ScanGeometry& geom, const SegmentationParams& params,
             std::vector<std::vector<int>>& components);

// True if the two voxels satisfy eqs. 4.1-4.3 (exposed for tests).
bool linked(const SuperVoxel& a, const SuperVoxel& b, const ScanGeometry& geom,
            const SegmentationParams& params);

// Extent, oriented dimensions and angular span of an object from its voxels' points.
void describe_object(const ScanPoints& scan, const VoxelSet& set, Object& obj);

// segment() + describe_object() for every component.
void make_objects(const ScanPoints& scan, const VoxelSet& set, const ScanGeometry& geom,
                  const SegmentationParams& params, std::vector<Object>& objects);

}  // namespace persontrack::perception
