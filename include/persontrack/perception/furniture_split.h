// A person standing against a desk or beside a cart chains into one object too long for a
// person (thesis 4.3 links touching voxels). The person is the column rising above the rest.
#pragma once

#include <vector>

#include "persontrack/perception/classifier.h"
#include "persontrack/perception/params.h"
#include "persontrack/perception/scan_points.h"
#include "persontrack/perception/segmentation.h"
#include "persontrack/perception/supervoxel.h"

namespace persontrack::perception {

// Splits `obj` into the voxels within p.furniture_column_radius (ground plane) of its top's
// position and the rest, when the rest stays p.furniture_rise below that top. Returns false and
// leaves `column` and `rest` alone when there is no such column.
bool split_rising_column(const ScanPoints& scan, const VoxelSet& set, const Object& obj,
                         const SegmentationParams& p, Object& column, Object& rest);

// Every object the shape voter rejects (an object only the shape voter can make a person) whose
// rising column it accepts becomes that column, and the rest is appended as another object.
// Off unless seg.split_furniture.
void split_furniture(const ScanPoints& scan, const VoxelSet& set, const SegmentationParams& seg,
                     const ClassifierParams& cls, const GroundContext& ground,
                     std::vector<Object>& objects);

}  // namespace persontrack::perception
