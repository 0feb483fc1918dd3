// Angular layout of the destaggered image: which rows and columns can hold a point near a given
// one.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "persontrack/perception/scan_points.h"

namespace persontrack::perception {

struct ScanGeometry {
    int w = 0, h = 0;
    std::vector<float> altitude;  // rad per row (beam elevation, from the directions)
    float col_step = 0;           // rad between neighbouring columns
    float az0 = 0;                // rad, azimuth of column 0
    float az_sign = -1;           // azimuth change per column (+1 or -1) * col_step
    float max_row_step = 0;       // rad, widest gap between neighbouring beams
    float az_slack = 0;           // rad, largest pixel azimuth error against its column's nominal
    // Points are in the level frame of a tilted sensor (level_frame.h); rows and columns are
    // the sensor's, so a point's beam angles are read after turning it back.
    bool levelled = false;
    Eigen::Matrix3f to_sensor = Eigen::Matrix3f::Identity();

    bool valid() const { return w > 0 && h > 0; }
    // Column nearest to an azimuth (rad), in [0, w).
    int col_of(float azimuth) const;
    // Rows whose beam altitude lies within [el - half, el + half]; r0 > r1 when none.
    void rows_within(float el, float half, int& r0, int& r1) const;
    // Half-width in columns of a cone of angular radius `half` rad around elevation `el` rad
    // (azimuth spans widen by 1 / cos(el) off the horizon; all columns if too wide).
    int col_half_window(float half, float el) const;
    // Beam elevation and azimuth (rad, sensor frame) of the direction to p (perception frame).
    float elevation_of(const Eigen::Vector3f& p) const;
    float azimuth_of(const Eigen::Vector3f& p) const;
};

// Reads the geometry from the per-pixel directions (the same for every scan of a sensor).
ScanGeometry make_scan_geometry(const ScanPoints& scan);

// Whether something closer than c (by 0.4 m, returns beyond min_range) covers at least half the
// pixels around c's direction this scan: a track there is hidden, not gone.
bool hidden_behind_closer(const ScanPoints& scan, const ScanGeometry& geom,
                          const Eigen::Vector3f& c, float min_range);

// The angle a (rad) in [-pi, pi].
float wrap_angle(float a);

// Angular radius (rad) of a sphere of `radius` seen from distance `dist`, plus a safety margin.
float cone_half_angle(float radius, float dist);

}  // namespace persontrack::perception
