// Internal: everything the daemon's three threads share, and who may touch what.
#pragma once

#include <pthread.h>

#include <atomic>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "persontrack/daemon/config.h"
#include "persontrack/daemon/daemon.h"
#include "persontrack/daemon/latest_queue.h"
#include "persontrack/io/udp_receiver.h"
#include "persontrack/ouster/imu_packet.h"
#include "persontrack/ouster/lidar_scan.h"
#include "persontrack/ouster/mode_check.h"
#include "persontrack/ouster/scan_batcher.h"
#include "persontrack/ouster/sensor_info.h"
#include "persontrack/output/http_server.h"
#include "persontrack/output/tcp_server.h"
#include "persontrack/perception/frame_result.h"

namespace persontrack::daemon {

// The host's wall clock in ns since the epoch (the stream's `time`), for all three threads.
inline uint64_t host_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::system_clock::now().time_since_epoch())
        .count();
}

using Steady = std::chrono::steady_clock;

struct ScanItem {
    ouster::LidarScan scan;
    uint64_t complete_host_ns = 0;  // host time the last packet of the scan arrived
    Steady::time_point complete;
    uint64_t generation = 0;  // sensor-info generation the scan was decoded with
};

// Input-side counters, copied out under a mutex so the worker's STATUS sees a consistent set.
struct InputCounters {
    ouster::BatcherCounters batcher;
    uint64_t imu_packets = 0, imu_bad = 0, other_packets = 0, filtered = 0, receive_errors = 0;
    uint64_t mode_mismatch_scans = 0;  // scans not processed: the stream is in another lidar mode
};

using WorkGuard = boost::asio::executor_work_guard<boost::asio::io_context::executor_type>;

struct Daemon::State {
    DaemonConfig config;
    DaemonOptions options;
    Steady::time_point started = Steady::now();

    // Sensor description; replaced (generation + 1) after a sensor restart with new metadata.
    std::mutex info_mutex;
    ouster::SensorInfo info;
    uint64_t info_generation = 0;
    std::string metadata_from;

    // Input thread: sockets or replay, and the batcher (only that thread touches it).
    boost::asio::io_context io_in;
    std::optional<WorkGuard> io_in_work;
    std::thread input_thread;
    std::unique_ptr<io::UdpReceiver> lidar_rx, imu_rx;
    // Republishes the receive counters while nothing reaches on_lidar (a foreign-only source).
    std::unique_ptr<boost::asio::steady_timer> counters_timer;
    std::unique_ptr<ouster::ScanBatcher> batcher;
    uint64_t batcher_generation = 0;
    ouster::LidarScan scratch;
    ouster::ImuFormat imu_format;                // IMU packets of the batcher's metadata
    std::vector<ouster::ImuSample> imu_scratch;  // one packet's samples (input thread)
    uint64_t seen_wrong_size = 0, seen_init_changes = 0;
    bool mismatch_reported = false;
    ouster::ModeCheck mode_check;  // lidar mode of the stream vs the metadata (mode_check.h)
    ouster::BatcherCounters batcher_base;  // counts of batchers replaced (replay loops, restarts)
    std::thread refetch_thread;
    std::atomic<bool> refetching{false};

    std::mutex input_mutex;
    InputCounters input;                         // guarded by input_mutex
    std::vector<ouster::ImuSample> imu_samples;  // for the worker's view-motion check; input_mutex
    std::atomic<int64_t> last_packet_ns{0};      // steady clock, for "no data" errors
    std::atomic<bool> replay_done{false};

    LatestQueue<ScanItem> queue;

    // Worker thread: pipeline and the line outputs (UDP, file), STATUS/ERROR.
    std::thread worker_thread;
    std::atomic<bool> reload_requested{false};
    std::atomic<bool> reset_requested{false};
    std::mutex errors_mutex;
    std::vector<std::string> pending_errors;  // from the input thread, sent by the worker
    std::atomic<uint64_t> frames_processed{0};

    // Output thread: TCP server and signals.
    boost::asio::io_context io_out;
    std::optional<WorkGuard> io_out_work;
    std::thread output_thread;
    std::unique_ptr<output::TcpServer> tcp;
    std::unique_ptr<output::HttpServer> http;  // output.http: its own thread (live view)
    std::mutex version_mutex;
    std::string version;  // the VERSION line new clients get
    // ERROR lines of conditions holding now (key -> line), sent to new clients after VERSION;
    // guarded by version_mutex.
    std::map<std::string, std::string> conditions;

    std::atomic<bool> stopping{false};
    std::mutex stop_mutex;
    std::condition_variable stop_cv;
    bool stop_requested = false;
    bool stopped = false;
    bool started_threads = false;
    std::atomic<bool> running{false};  // run() owns the teardown

    State(DaemonConfig c, DaemonOptions o)
        : config(std::move(c)),
          options(std::move(o)),
          queue(static_cast<size_t>(config.sensor.scan_queue)) {}

    void teardown();    // daemon.cpp: stop the threads in order, close clients
    void start_http();  // daemon.cpp: output.http's server, when set
    // daemon_input.cpp
    void start_input();
    void on_lidar(const uint8_t* data, size_t size, uint64_t host_ns);
    void on_imu(const uint8_t* data, size_t size);
    void replay_loop();
    void apply_new_info(const ouster::SensorInfo& info);
    void replace_batcher(const ouster::SensorInfo& info);
    void publish_input_counters();
    void check_lidar_mode(const ouster::BatcherCounters& counters);
    void publish_counters_tick();
    // daemon_lines.cpp: what a new TCP client gets first, and the conditions in it
    std::vector<std::string> greeting();
    std::string version_now();
    void set_condition(const std::string& key, const std::string& error_line);
    void clear_condition(const std::string& key);
    // daemon_worker.cpp
    class Worker;  // the worker thread's own state and the steps of its loop
    void worker_loop();
    void post_error(const std::string& message);
    InputCounters input_counters();
};

// Names the calling thread (top -H, /proc/PID/task/*/comm, the daemon benchmark): at most 15 chars.
inline void name_thread(const char* name) { pthread_setname_np(pthread_self(), name); }

// daemon_lines.cpp: the VERSION line with the daemon's extra fields.
// `tilt`: what the pipeline levels with (issue 14), unknown until the first background;
// `level_frame`: tracks are in the level frame (pipeline.level.level_frame_tracks).
std::string daemon_version_line(const ouster::SensorInfo& info, const std::string& preset,
                                const SiteConfig& site, const perception::Tilt& tilt = {},
                                bool level_frame = false);

}  // namespace persontrack::daemon
