// Is the sensor's view moving? (issue 20: a sensor bumped, re-aimed or on a moving mount.)
// Plain data in (range images, IMU samples), plain data out; no sockets, files or threads.
//
// Two witnesses, either suffices to say "moving":
//  - the lidar: the share of returns whose range left the reference view (the view the
//    background was built from, slowly updated where the scene itself changes) or changed
//    from the previous scan;
//  - the IMU (when its packets arrive): the bias-free gyro integrated over the last half second,
//    or the accelerometer leaving its own recent mean (a bump, a tilt in progress, a vehicle).
// The view is still again after still_scans scans in a row that agree with each other and a
// quiet IMU; the caller then rebuilds its background from that scan.
#pragma once

#include <cstdint>
#include <vector>

#include "persontrack/ouster/imu_packet.h"

namespace persontrack::perception {

struct ViewMotionParams {
    bool enabled = true;
    // A pixel changed when both scans have a return and the ranges differ by more than
    // tolerance_m + tolerance_rel * range (noise is ~1 cm; persons and doors stay local).
    float tolerance_m = 0.10f;
    float tolerance_rel = 0.02f;
    // Changed shares that mean "the view moved". The suite's busiest scenes (8 persons, a person
    // at 0.9 m) reach 0.14 vs the reference and 0.055 scan to scan; a 5-degree turn gives 0.57,
    // a 1-degree 8 Hz vibration 0.09-0.23 scan to scan.
    float moved_share = 0.30f;       // vs the reference view
    float moved_step_share = 0.12f;  // vs the previous scan
    float still_share = 0.08f;       // scan-to-scan changed share under this: the view is still
    int still_scans = 5;             // still scans in a row before the view counts as settled
    int absorb_scans = 50;           // a pixel changed but steady this long joins the reference
    int min_compared = 500;          // fewer pixels with returns in both: the lidar cannot tell
    float imu_rotation_deg = 0.5f;   // gyro rotation within ~0.5 s
    float imu_accel_g = 0.05f;       // accelerometer off its 1 s mean
};

struct ImuReading {
    uint64_t time_ns = 0;  // sensor clock (the packet's gyro timestamp)
    float accel_g[3] = {0, 0, 0};
    float gyro_dps[3] = {0, 0, 0};
};

// A decoded IMU packet as the detector takes it (its gyro timestamp).
ImuReading imu_reading(const ouster::ImuSample& sample);

struct ViewMotionResult {
    bool moving = false;      // the view moves (or has moved and not settled yet)
    bool started = false;     // moving began with this scan
    bool settled = false;     // still again with this scan: rebuild the background from it
    int moves = 0;            // times moving began since construction / reset
    float changed_share = 0;  // vs the reference view, 0..1
    float step_share = 0;     // vs the previous scan, 0..1
    bool imu_moving = false;  // the IMU alone says so (since the previous scan)
};

class ViewMotion {
public:
    explicit ViewMotion(const ViewMotionParams& params = {}) : p_(params) {}
    void set_params(const ViewMotionParams& params) { p_ = params; }
    void reset();  // forget everything (sensor restart, new mode)

    // IMU samples in arrival order, between scans.
    void add_imu(const ImuReading& reading);
    // One scan's ranges (metres per pixel, 0 = no return), any fixed pixel order.
    ViewMotionResult update(const std::vector<float>& range_m);

private:
    struct Shares {
        float ref = 0, step = 0;
        bool known = false;  // enough pixels compared
    };
    Shares compare(const std::vector<float>& range_m);

    ViewMotionParams p_;
    std::vector<float> ref_, prev_;
    std::vector<uint16_t> steady_;  // per pixel: scans changed vs ref yet steady
    bool moving_ = false;
    int still_run_ = 0;
    int moves_ = 0;
    // IMU state.
    int imu_samples_ = 0;
    uint64_t imu_last_ns_ = 0;
    double bias_[3] = {0, 0, 0}, angle_[3] = {0, 0, 0};
    double acc_fast_[3] = {0, 0, 0}, acc_slow_[3] = {0, 0, 0};
    bool imu_flag_ = false;  // moving seen since the previous scan
};

}  // namespace persontrack::perception
