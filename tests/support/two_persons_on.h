// The suite's two-persons office seen by another built-in sensor and lidar mode (RNG19 profile):
// the benchmarks' scene at every beam count and column count.
#pragma once

#include <fstream>
#include <iterator>
#include <string>

#include "persontrack/sim/scenario.h"

namespace pt_test {

inline persontrack::sim::Scenario two_persons_on(const std::string& source_dir, const char* model,
                                                 const char* mode) {
    const std::string path = source_dir + "/tools/scenarios/two-persons.yaml";
    std::ifstream in(path);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string from = "  lidar_mode: 1024x10\n  profile: LEGACY\n";
    text.replace(text.find(from), from.size(),
                 std::string("  metadata: builtin:") + model + "\n  lidar_mode: " + mode +
                     "\n  profile: RNG19_RFL8_SIG16_NIR16\n");
    return persontrack::sim::parse_scenario(text, path);
}

}  // namespace pt_test
