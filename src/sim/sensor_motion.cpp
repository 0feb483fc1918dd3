// Sensor motion: smooth turns (s-curve over their duration) and a circular angular wobble.
#include "persontrack/sim/sensor_motion.h"

#include <algorithm>
#include <cmath>

namespace persontrack::sim {

namespace {

struct Angles {  // degrees
    double yaw = 0, pitch = 0, roll = 0;
};

double smoothstep(double x) {
    x = std::clamp(x, 0.0, 1.0);
    return x * x * (3 - 2 * x);
}

Angles angles_at(const SensorSpec& s, double t) {
    Angles a{s.yaw_deg, s.pitch_deg, s.roll_deg};
    for (const SensorTurn& turn : s.motion.turns) {
        const double u = turn.over > 0 ? smoothstep((t - turn.at) / turn.over) : t >= turn.at;
        a.yaw += turn.yaw_deg * u;
        a.pitch += turn.pitch_deg * u;
        a.roll += turn.roll_deg * u;
    }
    const SensorVibration& v = s.motion.vibration;
    if (v.amplitude_deg > 0 && t >= v.from && t < v.to) {
        // Pitch and yaw in quadrature: the beam axis circles, as on a wobbling pole.
        const double ph = 2 * kPi<double> * v.frequency_hz * (t - v.from);
        a.pitch += v.amplitude_deg * std::sin(ph);
        a.yaw += v.amplitude_deg * (1 - std::cos(ph));
    }
    return a;
}

}  // namespace

Frame3 sensor_pose(const SensorSpec& s, double t) {
    const Angles a = angles_at(s, t);
    return ypr_frame(deg2rad(a.yaw), deg2rad(a.pitch), deg2rad(a.roll));
}

V3 sensor_gyro_dps(const SensorSpec& s, double t) {
    // Body rate from two nearby poses: R(t)^T R(t + dt) ~ I + [w]x dt.
    constexpr double dt = 1e-5;
    const Frame3 a = sensor_pose(s, t), b = sensor_pose(s, t + dt);
    const Frame3 d = a.transpose() * b;
    const double k = 180.0 / kPi<double> / dt;
    return {0.5 * (d(2, 1) - d(1, 2)) * k, 0.5 * (d(0, 2) - d(2, 0)) * k,
            0.5 * (d(1, 0) - d(0, 1)) * k};
}

V3 sensor_accel_g(const SensorSpec& s, double t) {
    return sensor_pose(s, t).transpose() * V3::UnitZ();
}

}  // namespace persontrack::sim
