// Helpers shared by the simulator tests: scenario paths and small in-memory scenarios.
#pragma once

#include <string>

#include "persontrack/sim/scenario.h"
#include "support/paths.h"

namespace pt_test {

inline std::string scenario_path(const std::string& name) {
    return (source_dir() / "tools" / "scenarios" / (name + ".yaml")).string();
}

inline persontrack::sim::Scenario scenario(const std::string& name) {
    return persontrack::sim::load_scenario(scenario_path(name));
}

// An empty 12 x 7 m office with one standing person 4 m ahead of the sensor.
inline std::string one_person_yaml(const std::string& sensor_extra = "") {
    return "duration: 2\n"
           "sensor: {position: [0.6, 3.5], height: 1.3" +
           sensor_extra +
           "}\n"
           "room: {size: [12, 7], height: 2.8}\n"
           "objects:\n"
           "  - {at: [8.0, 1.0], size: [1.0, 0.6, 0.8], material: wood}\n"
           "persons:\n"
           "  - {id: 1, height: 1.75, start: [4.6, 3.5], heading: 180}\n";
}

}  // namespace pt_test
