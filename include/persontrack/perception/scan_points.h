// The perception layer's input: one scan as an organized, destaggered point image.
#pragma once

#include <cstdint>
#include <vector>

#include "persontrack/ouster/lidar_scan.h"
#include "persontrack/ouster/sensor_info.h"
#include "persontrack/ouster/xyz_lut.h"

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

    void resize(int width, int height);  // sizes every array, zeroes the point data
};

// Converts a decoded scan with the sensor's lookup table (and pixel shifts for destaggering).
void make_scan_points(const ouster::LidarScan& scan, const ouster::XYZLut& lut,
                      const std::vector<int>& pixel_shift_by_row, ScanPoints& out);

}  // namespace persontrack::perception
