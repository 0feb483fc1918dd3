// Zones and lines in the site frame (docs/zones.md): the zones file's plain data and its loader.
#pragma once

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace persontrack::zones {

// what() is one line: "FILE:LINE:COL: zones[2].polygon: what is wrong" (exit kExitConfig).
struct ZoneFileError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct Point2 {
    double x = 0, y = 0;
};

// count: enter/exit, occupancy, dwell; line: crossings in/out; exclude: tracks born or living
// inside are not reported.
enum class ZoneKind { Count, Line, Exclude };
const char* to_string(ZoneKind kind);

struct Zone {
    std::string name;
    ZoneKind kind = ZoneKind::Count;
    std::vector<Point2> points;  // polygon (count, exclude; closed implicitly) or polyline (line)
    double z_min = -std::numeric_limits<double>::infinity();  // height band of the track centre
    double z_max = std::numeric_limits<double>::infinity();
};

struct ZoneSet {
    std::vector<Zone> zones;
    // Width of the band centred on each edge: a track enters once half of it inside, exits once
    // half of it outside (a line: crosses once half of it beyond), so one wandering on an edge
    // does not count ten times.
    double hysteresis_m = 0.3;
    std::string source;  // the file, for messages
};

ZoneSet load_zones(const std::string& path);  // throws ZoneFileError
ZoneSet parse_zones(const std::string& yaml_text, const std::string& source);

}  // namespace persontrack::zones
