// Per-pixel unit directions and offsets so that xyz = range * direction + offset (SDK formula).
#pragma once

#include <vector>

#include "persontrack/ouster/lidar_scan.h"
#include "persontrack/ouster/sensor_info.h"

namespace persontrack::ouster {

struct XYZLut {
    int w = 0;
    int h = 0;
    // Row-major [row * w + col] of the STAGGERED image, 3 values per pixel, metres.
    std::vector<double> direction;  // metres per metre of range
    std::vector<double> offset;     // metres
    // The same in float, half the memory traffic for the float cartesian (error < 10 um at 100 m).
    std::vector<float> direction_f;
    std::vector<float> offset_f;
};

// Distance from the lidar axis to the beam origin in mm (range counts), as the SDK takes it.
double beam_offset_mm(const SensorInfo& info);

// Sensor frame (lidar_to_sensor_transform applied), as the SDK's make_xyz_lut(info, false).
XYZLut make_xyz_lut(const SensorInfo& info);

// xyz (3 per pixel, metres) for every pixel of a staggered scan; range 0 gives (0,0,0).
void cartesian(const LidarScan& scan, const XYZLut& lut, std::vector<double>& xyz);
void cartesian(const LidarScan& scan, const XYZLut& lut, std::vector<float>& xyz);

}  // namespace persontrack::ouster
