// View motion: range images compared with a reference view and the previous scan, plus the IMU.
#include "persontrack/perception/view_motion.h"

#include <algorithm>
#include <cmath>

#include "persontrack/perception/view_compare.h"

namespace persontrack::perception {

namespace {

constexpr int kImuWarmup = 10;        // samples averaged for the gyro bias and accel mean first
constexpr double kAngleLeakS = 0.5;   // gyro rotation is summed over about this long
constexpr double kAccelFastS = 0.05;  // accelerometer now ...
constexpr double kAccelSlowS = 1.0;   // ... against its mean over about this long
constexpr double kBiasS = 10.0;       // the gyro bias follows (while still) this slowly
constexpr double kMaxImuGapS = 0.05;  // a longer gap (lost packets) is not integrated across

double norm3(const double v[3]) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

}  // namespace

ImuReading imu_reading(const ouster::ImuSample& s) {
    ImuReading r;
    r.time_ns = s.gyro_timestamp_ns;
    for (int k = 0; k < 3; ++k) {
        r.accel_g[k] = s.accel_g[k];
        r.gyro_dps[k] = s.gyro_dps[k];
    }
    return r;
}

void ViewMotion::reset() {
    const ViewMotionParams p = p_;
    *this = ViewMotion(p);
}

void ViewMotion::add_imu(const ImuReading& r) {
    const double dt = imu_samples_ == 0 || r.time_ns <= imu_last_ns_
                          ? 0.0
                          : std::min(double(r.time_ns - imu_last_ns_) * 1e-9, kMaxImuGapS);
    imu_last_ns_ = r.time_ns;
    if (imu_samples_ < kImuWarmup) {  // running means: the bias and where gravity points
        const double n = ++imu_samples_;
        for (int k = 0; k < 3; ++k) {
            bias_[k] += (r.gyro_dps[k] - bias_[k]) / n;
            acc_slow_[k] += (r.accel_g[k] - acc_slow_[k]) / n;
            acc_fast_[k] = acc_slow_[k];
        }
        return;
    }
    ++imu_samples_;
    const double leak = 1.0 - dt / kAngleLeakS;
    const double af = std::min(1.0, dt / kAccelFastS), as = std::min(1.0, dt / kAccelSlowS);
    double dev[3];
    for (int k = 0; k < 3; ++k) {
        angle_[k] = angle_[k] * leak + (r.gyro_dps[k] - bias_[k]) * dt;
        acc_fast_[k] += (r.accel_g[k] - acc_fast_[k]) * af;
        acc_slow_[k] += (r.accel_g[k] - acc_slow_[k]) * as;
        dev[k] = acc_fast_[k] - acc_slow_[k];
    }
    const bool now = norm3(angle_) > p_.imu_rotation_deg || norm3(dev) > p_.imu_accel_g;
    imu_flag_ = imu_flag_ || now;
    if (!now && !moving_)
        for (int k = 0; k < 3; ++k) bias_[k] += (r.gyro_dps[k] - bias_[k]) * dt / kBiasS;
}

// Also sets prev_ to this scan.
ViewMotion::Shares ViewMotion::compare(const std::vector<float>& range) {
    ViewCompareParams cp;
    cp.tolerance_m = p_.tolerance_m;
    cp.tolerance_rel = p_.tolerance_rel;
    cp.absorb_scans = p_.absorb_scans;
    // The scene itself changed where a pixel is steady off the reference (a chair moved, a
    // person left): it joins the reference. Not while the view moves, whose reference is kept.
    cp.moving = moving_;
    const ViewCompareCounts c =
        compare_views(range.data(), ref_.data(), prev_.data(), steady_.data(), range.size(), cp);
    Shares s;
    s.known = c.n_ref >= p_.min_compared && c.n_prev >= p_.min_compared;
    s.ref = c.n_ref > 0 ? float(c.vs_ref) / float(c.n_ref) : 0.f;
    s.step = c.n_prev > 0 ? float(c.vs_prev) / float(c.n_prev) : 0.f;
    return s;
}

ViewMotionResult ViewMotion::update(const std::vector<float>& range) {
    ViewMotionResult out;
    if (!p_.enabled) return out;
    const bool imu = imu_flag_;
    imu_flag_ = false;
    if (ref_.size() != range.size()) {  // the first scan (or a new mode): the reference view
        ref_ = prev_ = range;
        steady_.assign(range.size(), 0);
        moving_ = false;
        still_run_ = 0;
        out.moves = moves_;
        return out;
    }
    const Shares sh = compare(range);
    out.changed_share = sh.ref;
    out.step_share = sh.step;
    out.imu_moving = imu;
    const bool lidar_moved = sh.known && (sh.ref > p_.moved_share || sh.step > p_.moved_step_share);
    if (!moving_) {
        if (lidar_moved || imu) {
            moving_ = true;
            out.started = true;
            ++moves_;
            still_run_ = 0;
        }
    } else {
        const bool still = !imu && (!sh.known || sh.step < p_.still_share);
        still_run_ = still ? still_run_ + 1 : 0;
        if (still_run_ >= p_.still_scans) {  // settled: this view is the new reference
            moving_ = false;
            out.settled = true;
            ref_ = range;
            std::fill(steady_.begin(), steady_.end(), uint16_t(0));
        }
    }
    out.moving = moving_;
    out.moves = moves_;
    return out;
}

}  // namespace persontrack::perception
