// Tracks of several sensors, each already in the site frame, fused into one set of site tracks
// with global ids (docs/fusion.md). Plain state and free functions: no sockets, no clock of its
// own; the caller passes the host receive time of every line (seconds, any steady origin).
//
//   Fusion f = make_fusion(params);
//   on_version(f, "persontrack/SN", version, now);
//   on_tracks(f, "persontrack/SN", frame, now);  // then, when cycle_ready(f, now):
//   FusedFrame out = fuse(f, now);
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "persontrack/fusion/sensor_lines.h"

namespace persontrack::fusion {

struct FuseParams {
    double gate_m = 1.0;          // a sensor's new track joins a fused track this close (m)
    double gate_speed = 1.2;      // ... whose velocity differs by at most this (m/s)
    double keep_m = 1.5;          // an existing link holds while its track stays this close
    double coast_gate_mps = 1.5;  // the join gate grows by this per second the fused track coasts
    double coast_s = 2.0;         // a fused track no sensor sees is kept (coasting) this long
    double silence_s = 1.0;       // a sensor with no TRACKS line for this long is gone
    double max_age_s = 0.25;      // a sensor frame older than this is not used (2.5 frames)
    double merge_m = 0.6;         // two fused tracks of disjoint sensors this close ...
    int merge_cycles = 3;         // ... for this many cycles in a row are one person
    double cycle_wait_s = 0.06;   // a cycle waits at most this for the slowest live sensor
};

// A sensor as the fusion knows it, keyed by its stream (MQTT topic prefix or host:port).
struct SensorState {
    std::string key, serial;
    SensorVersion version;
    bool has_version = false, gone = false, offline_will = false;
    double last_rx_s = -1;  // host time of its last TRACKS line
    double offset_s = 0;    // host receive time - sensor time, the smallest seen (drifting)
    bool has_offset = false;
    SensorFrame latest;        // in the site frame
    double latest_time_s = 0;  // latest's sensor time on the host clock
    bool fresh = false;        // a frame not yet used by a cycle
    uint64_t frames = 0, bad_lines = 0, no_pose_frames = 0;
    std::map<int64_t, int64_t> links;  // its track id -> fused id
};

struct FusedTrack {
    int64_t id = 0;
    bool confirmed = true;
    double x = 0, y = 0, z = 0, vx = 0, vy = 0;
    double width = 0, length = 0, height = 0;
    int points = 0;
    int64_t age = 0, missed = 0;  // cycles since born; cycles no sensor saw it
    double updated_s = 0, seen_s = 0;
    std::vector<std::string> sources;  // serials of the sensors that see it now
    std::map<int64_t, int> near;       // other fused id -> cycles in a row within merge_m
};

struct FusedInput {
    std::string serial;
    uint32_t frame_id = 0;
};

struct FusedFrame {
    uint64_t cycle = 0;
    double time_s = 0;               // host time the cycle ran
    std::vector<FusedTrack> tracks;  // confirmed and coasting
    std::vector<FusedInput> inputs;  // the newest frame of each sensor used
};

struct Fusion {
    FuseParams p;
    std::map<std::string, SensorState> sensors;
    std::vector<FusedTrack> tracks;
    int64_t next_id = 1;
    uint64_t cycles = 0;
    double pending_since_s = -1;  // first fresh frame not fused yet
};

Fusion make_fusion(const FuseParams& p);
void on_version(Fusion& f, const std::string& key, const SensorVersion& v, double now_s);
// A TRACKS line's frame (in the frame its VERSION says); false if it cannot be placed in the
// site frame (no VERSION yet, or a sensor-frame stream without a pose): dropped and counted.
bool on_tracks(Fusion& f, const std::string& key, SensorFrame frame, double now_s);
void on_offline(Fusion& f, const std::string& key, double now_s);
// Every live sensor has a fresh frame, or the oldest fresh one waited cycle_wait_s.
bool cycle_ready(const Fusion& f, double now_s);
FusedFrame fuse(Fusion& f, double now_s);
// Sensors silent for silence_s (or whose will said offline) are marked gone, their links cut;
// returns the keys newly gone. A gone sensor comes back with its next TRACKS line.
std::vector<std::string> check_silence(Fusion& f, double now_s);

}  // namespace persontrack::fusion
