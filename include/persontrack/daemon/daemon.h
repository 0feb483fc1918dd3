// persontrackd's engine (docs/design.md, "The daemon"): an input thread (UDP sockets or a paced
// capture) batching packets into scans, a bounded newest-wins scan queue, one pipeline worker
// writing TRACKS/STATUS/ERROR lines, and an output thread serving TCP clients.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "persontrack/daemon/config.h"

namespace persontrack::daemon {

// what() is one line; exit_code is one of persontrack/exit_codes.h.
struct DaemonError : std::runtime_error {
    DaemonError(const std::string& what, int code) : std::runtime_error(what), exit_code(code) {}
    int exit_code;
};

struct DaemonOptions {
    std::string config_path;          // re-read on reload ("" = defaults + overrides)
    std::vector<Override> overrides;  // re-applied on reload
    std::string replay_path;          // feed this capture instead of opening UDP sockets
    double replay_rate = 1.0;         // capture-time speed; 0 = as fast as possible
    bool replay_loop = false;
    bool exit_after_replay = true;  // stop when the capture ends (not looping)
    bool handle_signals = true;     // SIGTERM/SIGINT stop, SIGHUP reload (run() only)
};

// Counters a caller (tests, the benchmark) can read while the daemon runs.
struct DaemonSnapshot {
    uint64_t lidar_packets = 0, imu_packets = 0, filtered = 0;
    uint64_t scans_complete = 0, scans_incomplete = 0, scans_dropped = 0;
    uint64_t lost_packets = 0, late_packets = 0, bad_packets = 0;
    uint64_t frames_processed = 0;
    int clients = 0;
    bool replay_done = false;
};

// --check-config: loads the metadata the daemon would start with (a replay's X.json, else
// sensor.metadata; a sensor.host is not contacted) and checks it as start() does. Returns what
// was found ("FILE: PROD_LINE LIDAR_MODE PROFILE"); throws DaemonError with start()'s one-line
// message and exit code (65 not usable metadata, 66 missing).
std::string check_metadata(const DaemonConfig& config, const std::string& replay_path = "");

class Daemon {
public:
    Daemon(DaemonConfig config, DaemonOptions options);
    ~Daemon();
    Daemon(const Daemon&) = delete;
    Daemon& operator=(const Daemon&) = delete;

    // Loads metadata, binds every socket and starts the threads. Throws DaemonError.
    void start();
    // start() (if not yet), READY=1, then waits for stop() or a signal; returns the exit code.
    int run();
    void stop();    // thread-safe, async-signal-unsafe: call from a thread, not a handler
    void reload();  // thread-safe: re-read the config, apply pipeline/output settings
    bool wait_stopped(double timeout_s);  // true once stop has completed

    uint16_t tcp_port() const;   // bound ports (config port 0 picks free ones)
    uint16_t http_port() const;  // output.http.listen's bound port, 0 when off
    uint16_t lidar_port() const;
    uint16_t imu_port() const;
    DaemonSnapshot snapshot() const;

private:
    struct State;
    std::unique_ptr<State> state_;
};

}  // namespace persontrack::daemon
