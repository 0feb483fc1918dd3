// A gravity-aligned view of a tilted sensor (issue 14): where "up" points, from the IMU's
// accelerometer averaged while still or, without IMU packets, from the floor of the first scan;
// the rotation that levels the scan, so heights, floor contact and wall normals hold at any tilt.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <deque>

#include "persontrack/perception/frame_result.h"
#include "persontrack/perception/params.h"
#include "persontrack/perception/scan_points.h"
#include "persontrack/perception/view_motion.h"

namespace persontrack::perception {

struct VoxelSet;

// Mean accelerometer direction over the last still samples (specific force: +1 g up at rest).
class GravityEstimator {
public:
    void add(const ImuReading& r, const LevelParams& p);
    // Unit "up" in the sensor frame; false with too few still samples.
    bool up(const LevelParams& p, Eigen::Vector3f& out) const;
    void reset() { samples_.clear(); }

private:
    std::deque<Eigen::Vector3d> samples_;  // the newest kMaxSamples still ones
};

// "Up" in the sensor frame from the floor: the largest plane of flat voxels below the sensor
// within 30 degrees of the sensor's z (RANSAC, deterministic). False when none is found.
bool floor_up(const VoxelSet& voxels, Eigen::Vector3f& out);

// Pitch and roll (degrees) of a sensor whose "up" is u, and the rotation sensor -> level frame
// (z along u, x the sensor's x turned onto the horizontal plane).
Tilt tilt_of(const Eigen::Vector3f& up, TiltSource source);
Eigen::Matrix3f level_rotation(const Tilt& tilt);

// out = the scan with points and beam directions rotated by `to_level` (ranges unchanged).
void level_scan(const ScanPoints& in, const Eigen::Matrix3f& to_level, ScanPoints& out);

// Positions and ground-plane velocities of level-frame tracks back in the sensor frame.
void tracks_to_sensor(const Eigen::Matrix3f& to_level, std::vector<TrackOutput>& tracks);

}  // namespace persontrack::perception
