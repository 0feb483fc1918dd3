// The perception layer's input: one scan as an organized, destaggered point image.
#pragma once

#include <cstdint>
#include <vector>

#include "persontrack/ouster/lidar_scan.h"
#include "persontrack/perception/point_lut.h"

namespace persontrack::perception {

struct ScanPoints {
    int w = 0;
    int h = 0;
    uint32_t frame_id = 0;
    uint64_t sensor_time_ns = 0;
    // Per pixel, row-major [row * w + col] of the DESTAGGERED image, so neighbouring columns are
    // neighbouring azimuths. Metres in the sensor frame; range 0 marks "no return".
    std::vector<float> x, y, z;
    std::vector<float> range_m;
    std::vector<uint16_t> signal;  // "intensity" in the thesis
    std::vector<uint8_t> reflectivity;
    // Unit beam direction per pixel (also where there is no return): the perception layer finds
    // neighbours and background intervals along these rays. range_m is |(x, y, z)|.
    std::vector<float> dir_x, dir_y, dir_z;
    // The PointLut id whose rays dir_* hold (0: none): make_scan_points copies them only when
    // the LUT changes. Code that writes dir_* itself leaves it 0 (resize() sets it so).
    uint64_t rays_from = 0;

    void resize(int width, int height);  // sizes every array, zeroes the point data
};

// Converts a decoded scan with the sensor's point geometry (make_point_lut). A scan the LUT does
// not fit (other mode, no range) gives range 0 everywhere.
void make_scan_points(const ouster::LidarScan& scan, const PointLut& lut, ScanPoints& out);

}  // namespace persontrack::perception
