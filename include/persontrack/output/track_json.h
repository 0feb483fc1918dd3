// The track stream's JSON lines (docs/protocol.md): VERSION, TRACKS, STATUS, ERROR.
#pragma once

#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "persontrack/perception/frame_result.h"

namespace persontrack::output {

constexpr int kProtoMajor = 1;
constexpr int kProtoMinor = 0;

// One TRACKS line (no trailing newline). host_time_ns is the host's wall clock in ns since epoch.
std::string tracks_line(const perception::FrameResult& result, uint64_t host_time_ns,
                        double latency_ms);
// The fields every track object carries, in wire order, from the daemon's TrackOutput and the
// fusion's FusedTrack alike: doubles, so a fused position keeps the digits a float would lose.
struct TrackFields {
    int64_t id = 0;
    const char* state = "";
    double x = 0, y = 0, z = 0, vx = 0, vy = 0;
    double width = 0, length = 0, height = 0;
    int64_t points = 0, age = 0, missed = 0;
};
// Appends them to `o` (metres and m/s to the millimetre); the caller adds its own keys after.
void put_track_fields(nlohmann::ordered_json& o, const TrackFields& t);
// v rounded to 1/scale (r3 = millimetres); 0 for NaN and Inf, which JSON cannot carry.
double json_round(double v, double scale);

// ISO-8601 UTC with milliseconds: "2026-12-12T08:36:17.123Z".
std::string iso_time(uint64_t host_time_ns);

// The first line a TCP client gets: release, protocol version, and what the sensor is.
struct VersionInfo {
    std::string release;     // persontrack version, e.g. "0.1.0"
    std::string sensor;      // prod_line, e.g. "OS-1-32-G" ("" when unknown)
    std::string lidar_mode;  // e.g. "1024x10"
    std::string preset;      // pipeline preset name
};
std::string version_line(const VersionInfo& info);

// About once a second: health counters since start.
struct StatusCounters {
    uint64_t host_time_ns = 0;
    double uptime_s = 0;
    uint64_t packets = 0;          // lidar packets accepted
    uint64_t packets_dropped = 0;  // malformed / wrong size / bad CRC / late
    uint64_t lost_columns = 0;     // columns never received (UDP loss)
    uint64_t frames = 0;           // complete scans assembled
    uint64_t frames_processed = 0;
    uint64_t frames_skipped = 0;  // dropped because the pipeline was busy (newest wins)
    double latency_ms_mean = 0;   // over the last status period
    double latency_ms_max = 0;
    int clients = 0;                     // connected TCP clients
    uint64_t clients_dropped_lines = 0;  // lines dropped for slow clients
    int tracks = 0;                      // confirmed tracks in the last frame
    bool background_ready = false;
};
std::string status_line(const StatusCounters& status);

// An error a client should see, e.g. {"class":"ERROR","time":"…","message":"metadata mismatch"}.
std::string error_line(const std::string& message, uint64_t host_time_ns);

}  // namespace persontrack::output
