// The simulator's moving sensor (scenario sensor.motion): keys and their errors, the IMU packets
// reading the turn, the rays following it, and no change at all for a still sensor.
#include <catch2/catch.hpp>
#include <cmath>

#include "persontrack/ouster/imu_packet.h"
#include "persontrack/sim/sensor_motion.h"
#include "persontrack/sim/simulator.h"
#include "sim_support.h"

using namespace persontrack;

namespace {

std::string error_of(const std::string& sensor_extra) {
    try {
        sim::parse_scenario(pt_test::one_person_yaml(sensor_extra), "t.yaml");
    } catch (const sim::ScenarioError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("sensor.motion keys parse, and mistakes name the field", "[sim][sensor-motion]") {
    const auto sc = sim::parse_scenario(
        pt_test::one_person_yaml(", motion: {turns: [{at: 1, over: 0.5, yaw: 5, pitch: -2}], "
                                 "vibration: {amplitude: 0.3, frequency: 12, from: 0.5, to: 1.5}}"),
        "t.yaml");
    REQUIRE(sc.sensor.motion.turns.size() == 1);
    CHECK(sc.sensor.motion.turns[0].yaw_deg == 5);
    CHECK(sc.sensor.motion.turns[0].pitch_deg == -2);
    CHECK(sc.sensor.motion.vibration.frequency_hz == 12);
    CHECK(sc.sensor.motion.any());
    CHECK_FALSE(sim::parse_scenario(pt_test::one_person_yaml(), "t.yaml").sensor.motion.any());
    CHECK(error_of(", motion: {spin: 1}") == "t.yaml:2:54: sensor.motion.spin: unknown key");
    CHECK(error_of(", motion: {turns: [{yaw: 5}]}").find("sensor.motion.turns.at: missing") !=
          std::string::npos);
    CHECK(error_of(", motion: {turns: [{at: 1, yaw: 120}]}").find("-90..90") != std::string::npos);
    CHECK(error_of(", motion: {vibration: {amplitude: 1, frequency: 0}}")
              .find("sensor.motion.vibration.frequency") != std::string::npos);
}

TEST_CASE("a turning sensor: the pose, the gyro and gravity follow it", "[sim][sensor-motion]") {
    // 10 degrees of yaw over 1 s from t = 1: the pose's heading moves by 10 degrees, the gyro's
    // z rate integrates to 10 degrees (peaking at 1.5 x 10 deg/s in the middle of the s-curve),
    // and gravity stays +1 g on z for a pure yaw; a pitch turn tips it.
    sim::SensorSpec s;
    s.motion.turns.push_back({1.0, 1.0, 10, 0, 0});
    const auto heading = [&](double t) {
        const auto f = sim::sensor_pose(s, t);
        return std::atan2(f(1, 0), f(0, 0)) * 180 / kPi<double>;
    };
    CHECK(heading(0.5) == Approx(0).margin(1e-9));
    CHECK(heading(3.0) == Approx(10).margin(1e-6));
    double integral = 0;
    for (double t = 0; t < 3; t += 0.001) integral += sim::sensor_gyro_dps(s, t).z() * 0.001;
    CHECK(integral == Approx(10).margin(0.05));
    CHECK(sim::sensor_gyro_dps(s, 1.5).z() == Approx(15).margin(0.05));
    CHECK(sim::sensor_accel_g(s, 1.5).z() == Approx(1).margin(1e-9));
    s.motion.turns[0] = {1.0, 1.0, 0, 10, 0};
    CHECK(std::asin(-sim::sensor_accel_g(s, 3.0).x()) * 180 / kPi<double> ==
          Approx(10).margin(1e-6));
}

TEST_CASE("the simulated IMU packets read the bump of sensor-bumped", "[sim][sensor-motion]") {
    // sensor-bumped turns 5 degrees over 0.3 s at 12 s: the frame at 12.1 s carries IMU
    // packets whose gyro z reads about 5 / 0.3 x 1.5 = 25 deg/s at its peak; a frame before it
    // reads only the 0.05 deg/s noise.
    sim::Simulator s(
        sim::load_scenario(
            (pt_test::source_dir() / "tests" / "scenarios" / "sensor-bumped.yaml").string()),
        1);
    sim::SimFrame f;
    auto peak_gyro_z = [&](int frame) {
        s.frame(frame, f);
        double peak = 0;
        for (const auto& d : s.datagrams(f))
            if (auto smp = ouster::parse_imu_packet(d.payload.data(), d.payload.size()))
                peak = std::max(peak, std::abs(double(smp->gyro_dps[2])));
        return peak;
    };
    CHECK(peak_gyro_z(100) < 0.3);
    CHECK(peak_gyro_z(121) > 20);
    CHECK(peak_gyro_z(121) < 26);
}
