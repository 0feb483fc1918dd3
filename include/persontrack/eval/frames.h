// The scorer's inputs: simulator truth (*.truth.jsonl) and the TRACKS lines of replay/daemon.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace persontrack::eval {

// Malformed input; what() is one line "FILE:LINE: field 'NAME': problem".
struct InputError : std::runtime_error {
    using std::runtime_error::runtime_error;
};
// The file is missing or unreadable (a different exit code than malformed content).
struct NoInputError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct TruthObject {
    int id = 0;
    std::string kind;  // "person", or the mover's kind ("cart", ...)
    double x = 0, y = 0, z = 0;
    double height = 0;     // of the box around the body (0 when the truth has none)
    int points = 0;        // lidar returns on the object in this frame
    bool visible = false;  // the simulator's own visibility flag
};

struct TruthFrame {
    uint32_t frame_id = 0;  // the sensor's 16-bit frame id as written
    uint64_t sensor_time_ns = 0;
    std::vector<TruthObject> persons;
    std::vector<TruthObject> movers;
};

struct TrackObject {
    int64_t id = 0;
    std::string state;  // "confirmed", "coasting", "tentative"
    double x = 0, y = 0, z = 0;
};

struct TrackFrame {
    uint32_t frame_id = 0;
    uint64_t sensor_time_ns = 0;
    double latency_ms = 0;
    std::vector<TrackObject> tracks;
    std::vector<TrackObject> tentative;  // only in files of pipeline.report_tentative: true
};

// Lines of other classes (VERSION, STATUS, ERROR) and blank lines are skipped in tracks files.
std::vector<TruthFrame> read_truth(const std::string& path);
std::vector<TrackFrame> read_tracks(const std::string& path);
// The same from text already in memory; name is used in error messages.
std::vector<TruthFrame> parse_truth(const std::string& text, const std::string& name);
std::vector<TrackFrame> parse_tracks(const std::string& text, const std::string& name);

}  // namespace persontrack::eval
