// A daemon's stream lines as the fusion reads them (docs/protocol.md): VERSION (serial, frame,
// site pose), TRACKS (confirmed and coasting tracks), the "offline" will on its status topic.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "persontrack/zones/site.h"

namespace persontrack::fusion {

struct SensorTrack {
    int64_t id = 0;
    bool confirmed = true;  // false: coasting (not seen this scan)
    double x = 0, y = 0, z = 0, vx = 0, vy = 0;
    double width = 0, length = 0, height = 0;
    int points = 0;
};

struct SensorFrame {
    uint32_t frame_id = 0;
    uint64_t sensor_time_ns = 0;
    std::vector<SensorTrack> tracks;
};

struct SensorVersion {
    std::string serial;  // sensor_sn
    std::string frame;   // sensor, site, level
    bool has_pose = false;
    zones::SitePose pose;
};

enum class LineKind { Version, Tracks, Offline, Other, Bad };

// What a line is; Bad for a line that is not a JSON object with a class (counted, not fatal).
LineKind line_kind(const std::string& line);
bool parse_version(const std::string& line, SensorVersion& out);
bool parse_tracks(const std::string& line, SensorFrame& out);  // false: malformed
// Tracks of a sensor-frame stream into the site frame (positions and velocities).
void frame_to_site(const zones::SitePose& pose, SensorFrame& frame);

}  // namespace persontrack::fusion
