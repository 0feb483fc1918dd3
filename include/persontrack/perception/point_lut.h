// Everything of a sensor's geometry that turns a scan into points, precomputed once in float and
// in the destaggered order of ScanPoints, so the per-scan work is a multiply-add per coordinate.
#pragma once

#include <cstdint>
#include <vector>

#include "persontrack/ouster/sensor_info.h"

namespace persontrack::perception {

struct PointLut {
    int w = 0;
    int h = 0;
    uint64_t id = 0;                // unique per make_point_lut call (0: empty); see ScanPoints
    std::vector<int> shift_by_row;  // destagger shift in [0, w): column c goes to (c + s) % w
    // Per pixel, [row * w + col] DESTAGGERED: unit beam direction, and metres per range count
    // along it (the SDK's make_xyz_lut direction; double, so points round as they always did).
    std::vector<float> dir_x, dir_y, dir_z;
    std::vector<double> per_count_x, per_count_y, per_count_z;
    // Per STAGGERED column: the beam origin's encoder part (metres, sensor frame). The SDK's
    // offset is origin - beam_offset_counts * direction: one origin per column instead of an
    // offset per pixel.
    std::vector<double> origin_x, origin_y, origin_z;
    double beam_offset_counts = 0;
};

// Empty (w = h = 0) when the metadata has no beam angles for its mode.
PointLut make_point_lut(const ouster::SensorInfo& info);

}  // namespace persontrack::perception
