// The sensor's own motion (scenario `sensor.motion`): bumps, re-aims and a vibrating mount, as
// its orientation and the gyro/accelerometer readings at any time.
#pragma once

#include "persontrack/sim/geometry.h"
#include "persontrack/sim/scenario.h"

namespace persontrack::sim {

// Sensor -> room rotation at scenario time t (s): the mounting yaw/pitch/roll plus every turn
// and the vibration. Without motion it is exactly the mounting rotation at every t.
Frame3 sensor_pose(const SensorSpec& sensor, double t);

// What a perfect IMU on the sensor reads at t: angular rate in the sensor frame (deg/s) and the
// specific force in g (+1 g up at rest: gravity seen through the current tilt). The sensor
// rotates about its own origin; the lever arm to the IMU is neglected.
V3 sensor_gyro_dps(const SensorSpec& sensor, double t);
V3 sensor_accel_g(const SensorSpec& sensor, double t);

}  // namespace persontrack::sim
