// Movement detection (thesis 4.2.2, Alg. 2) with the O(1) per-pixel background test, plus the
// points inside the regions of interest predicted by the tracker (4.5.3).
#pragma once

#include <cstdint>
#include <vector>

#include "persontrack/perception/background_model.h"
#include "persontrack/perception/params.h"
#include "persontrack/perception/scan_geometry.h"
#include "persontrack/perception/scan_points.h"
#include "persontrack/perception/tracker.h"

namespace persontrack::perception {

struct MovingPoints {
    std::vector<int> pixels;     // handed to voxelization: moving ones in pixel order, then ROIs'
    std::vector<uint8_t> flags;  // per pixel, 1 if in `pixels`
};

// Pixels with a return off the background model, and those inside the predicted ROIs (in front
// of the background surface when p.roi_skip_background_surface).
MovingPoints detect_moving(const ScanPoints& scan, const ScanGeometry& geom,
                           const BackgroundModel& model, const std::vector<RoiSphere>& rois,
                           const PipelineParams& p);

}  // namespace persontrack::perception
