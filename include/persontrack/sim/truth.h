// Per-frame ground truth (tools/scenarios/README.md "Truth") and its JSON line.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace persontrack::sim {

constexpr int kVisibleMinPoints = 20;  // docs/design.md: a truth person counts with >= 20 returns

struct ObjectTruth {
    int id = 0;
    std::string kind;            // "person" for persons; cart, chair, door for movers
    double x = 0, y = 0, z = 0;  // box centre, sensor frame, metres
    double width = 0, length = 0, height = 0;
    double heading = 0;     // radians, sensor frame, counter-clockwise from +x
    std::string pose;       // walk, stand, crouch, ... / moving, still, swinging
    int points = 0;         // lidar returns on the object in this frame
    bool visible = false;   // points >= kVisibleMinPoints
    std::string site_keys;  // site truth only: raw `"key":value,...` written after "visible"
};

struct FrameTruth {
    uint16_t frame_id = 0;
    uint64_t sensor_time_ns = 0;
    int index = 0;          // frame number from the start of the simulation
    std::string site_keys;  // site truth only: raw `"key":value,...` written after "index"
    std::vector<ObjectTruth> persons;
    std::vector<ObjectTruth> movers;
};

// One JSON object, no trailing newline, fixed key order and number format (byte-stable).
std::string truth_line(const FrameTruth& truth);
// The inverse, for tests and eval; throws std::runtime_error on malformed lines.
FrameTruth parse_truth_line(const std::string& line);

}  // namespace persontrack::sim
