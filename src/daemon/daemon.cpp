// Daemon lifecycle: metadata, sockets, threads up in order; down in reverse within ~1 s, with
// TCP clients drained and closed cleanly.
#include "persontrack/daemon/daemon.h"

#include <spdlog/spdlog.h>

#include <boost/asio/post.hpp>
#include <boost/asio/signal_set.hpp>
#include <csignal>
#include <filesystem>

#include "daemon_sinks.h"
#include "daemon_state.h"
#include "persontrack/daemon/metadata_source.h"
#include "persontrack/daemon/offline_replay.h"
#include "persontrack/daemon/sensor_configure.h"
#include "persontrack/daemon/systemd_notify.h"
#include "persontrack/exit_codes.h"
#include "persontrack/ouster/metadata.h"
#include "persontrack/output/file_sink.h"
#include "persontrack/output/live_page.h"
#include "persontrack/output/udp_publisher.h"

namespace persontrack::daemon {
namespace {

ouster::SensorInfo replay_metadata(const DaemonConfig& c, const std::string& pcap,
                                   std::string& from) {
    // The capture's own JSON wins (X.pcap -> X.json); else the configured file.
    const std::string beside = metadata_beside(pcap);
    from = std::filesystem::exists(beside) ? beside : c.sensor.metadata;
    if (!std::filesystem::exists(from))
        throw DaemonError(
            pcap + ": no metadata (" + beside + " or sensor.metadata " + c.sensor.metadata + ")",
            kExitNoInput);
    try {
        return ouster::load_metadata(from);
    } catch (const std::exception& e) {
        throw DaemonError(e.what(), kExitDataErr);
    }
}

}  // namespace

std::string check_metadata(const DaemonConfig& c, const std::string& replay_path) {
    std::string from;
    ouster::SensorInfo info;
    if (!replay_path.empty()) {
        if (!std::filesystem::exists(replay_path))
            throw DaemonError(replay_path + ": no such file", kExitNoInput);
        info = replay_metadata(c, replay_path, from);
    } else if (!c.sensor.host.empty()) {
        return "metadata from sensor.host " + c.sensor.host + " at start (not fetched now)";
    } else {
        try {
            info = obtain_metadata(c.sensor, from);  // the file: no host to ask
        } catch (const MetadataSourceError& e) {
            throw DaemonError(std::string("metadata: ") + e.what(), e.exit_code);
        }
    }
    if (info.columns_per_frame <= 0 || info.pixels_per_column <= 0)  // as start() judges it
        throw DaemonError(from + ": no usable lidar mode / pixels_per_column", kExitDataErr);
    return from + ": " + info.prod_line + " " + info.lidar_mode + " " +
           ouster::to_string(info.udp_profile_lidar);
}

void Daemon::State::teardown() {
    State& s = *this;
    notify_stopping();

    // Input first (nothing new arrives), then the worker, then drain and close TCP clients.
    s.stopping = true;
    s.queue.close();
    boost::asio::post(s.io_in, [&s] {
        if (s.lidar_rx) s.lidar_rx->close();
        if (s.imu_rx) s.imu_rx->close();
        if (s.counters_timer) s.counters_timer->cancel();
    });
    s.io_in_work.reset();
    if (s.input_thread.joinable()) s.input_thread.join();
    if (s.refetch_thread.joinable()) s.refetch_thread.join();
    if (s.worker_thread.joinable()) s.worker_thread.join();
    s.http.reset();  // viewers closed; its thread ends
    if (s.tcp) {
        s.tcp->shutdown();
        for (int i = 0; i < 100 && s.tcp->counters().clients > 0; ++i)
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    s.io_out_work.reset();
    s.io_out.stop();
    if (s.output_thread.joinable()) s.output_thread.join();
    s.lidar_rx.reset();
    s.imu_rx.reset();
    s.tcp.reset();
    spdlog::info("stopped after {} frames", s.frames_processed.load());
    {
        std::lock_guard<std::mutex> lock(s.stop_mutex);
        s.stopped = true;
    }
    s.stop_cv.notify_all();
}

Daemon::Daemon(DaemonConfig config, DaemonOptions options)
    : state_(std::make_unique<State>(std::move(config), std::move(options))) {}

Daemon::~Daemon() {
    State& s = *state_;
    stop();
    if (s.running)
        wait_stopped(5.0);  // run() on another thread tears down
    else if (s.started_threads && !s.stopped)
        s.teardown();
}

namespace {

// The sensor's metadata (the replay's file, or configure the sensor and fetch it), checked.
ouster::SensorInfo load_sensor(const DaemonConfig& config, const DaemonOptions& options,
                               std::string& metadata_from) {
    ouster::SensorInfo info;
    if (!options.replay_path.empty()) {
        if (!std::filesystem::exists(options.replay_path))
            throw DaemonError(options.replay_path + ": no such file", kExitNoInput);
        info = replay_metadata(config, options.replay_path, metadata_from);
    } else {
        try {
            if (config.sensor.configure) configure_sensor(config.sensor);
        } catch (const SensorHttpError& e) {
            throw DaemonError(std::string("sensor.configure: ") + e.what(), e.exit_code);
        }
        try {
            info = obtain_metadata(config.sensor, metadata_from);
        } catch (const MetadataSourceError& e) {
            throw DaemonError(std::string("metadata: ") + e.what(), e.exit_code);
        }
    }
    if (info.columns_per_frame <= 0 || info.pixels_per_column <= 0)
        throw DaemonError(metadata_from + ": no usable lidar mode / pixels_per_column",
                          kExitDataErr);
    spdlog::info("sensor {} {} {} ({}), metadata from {}", info.prod_line, info.lidar_mode,
                 ouster::to_string(info.udp_profile_lidar),
                 info.timestamp_mode.empty() ? "timestamp mode unknown" : info.timestamp_mode,
                 metadata_from);
    return info;
}

// Outputs first, so a bad destination or file fails before anything runs.
void check_outputs(const DaemonConfig& config, const std::string& prod_sn) {
    try {
        output::UdpPublisher check({config.output.udp.destinations,
                                    static_cast<size_t>(config.output.udp.max_datagram_bytes),
                                    config.output.udp.multicast_ttl});
    } catch (const std::exception& e) {
        throw DaemonError(e.what(), kExitConfig);
    }
    if (!config.output.file.path.empty()) {
        try {
            output::FileSink check(
                {config.output.file.path, config.output.file.max_bytes, config.output.file.keep});
        } catch (const std::exception& e) {
            throw DaemonError("output.file.path " + std::string(e.what()), kExitCantCreat);
        }
    }
    if (!config.output.mqtt.url.empty()) {
        try {
            mqtt_options(config.output.mqtt, prod_sn);  // password and CA files readable
        } catch (const std::exception& e) {
            throw DaemonError(e.what(), kExitConfig);
        }
    }
}

}  // namespace

// output.http: the live view's server on its own thread (docs/live-view.md).
void Daemon::State::start_http() {
    State& s = *this;
    const HttpConfig& h = s.config.output.http;
    if (h.listen.empty()) return;
    output::HttpServerOptions o;
    o.listen = h.listen;
    o.max_fps = h.max_fps;
    o.max_clients = h.max_clients;
    o.send_buffer_bytes = s.config.output.tcp.send_buffer_bytes;
    try {
        s.http = std::make_unique<output::HttpServer>(o, output::live_page_html());
    } catch (const std::exception& e) {
        throw DaemonError(e.what(), kExitIoErr);
    }
    spdlog::info("live view on http://{} (port {})", h.listen, s.http->port());
}

void Daemon::start() {
    State& s = *state_;
    if (s.started_threads) return;
    s.info = load_sensor(s.config, s.options, s.metadata_from);
    s.version = daemon_version_line(s.info, s.config.pipeline.preset, s.config.site);
    check_outputs(s.config, s.info.prod_sn);
    if (!s.config.output.tcp.listen.empty()) {
        output::TcpServerOptions o;
        o.listen = s.config.output.tcp.listen;
        o.max_clients = s.config.output.tcp.max_clients;
        o.queue_lines = static_cast<size_t>(s.config.output.tcp.queue_lines);
        o.disconnect_dropped = static_cast<size_t>(s.config.output.tcp.disconnect_dropped);
        o.send_buffer_bytes = s.config.output.tcp.send_buffer_bytes;
        try {
            s.tcp = std::make_unique<output::TcpServer>(s.io_out, o, [&s] { return s.greeting(); });
        } catch (const std::exception& e) {
            throw DaemonError(e.what(), kExitIoErr);
        }
        spdlog::info("track stream on tcp {} (port {})", o.listen, s.tcp->port());
    }
    s.start_http();
    s.start_input();  // throws DaemonError on a socket that cannot be bound
    s.io_out_work.emplace(s.io_out.get_executor());
    s.output_thread = std::thread([&s] {
        name_thread("pt-output");
        s.io_out.run();
    });
    s.worker_thread = std::thread([&s] {
        name_thread("pt-worker");
        try {
            s.worker_loop();
        } catch (const std::exception& e) {  // never expected; exit non-zero so systemd restarts
            spdlog::critical("pipeline worker: {}", e.what());
            std::lock_guard<std::mutex> lock(s.stop_mutex);
            s.stop_requested = true;
            s.stop_cv.notify_all();
        }
    });
    s.started_threads = true;
}

int Daemon::run() {
    State& s = *state_;
    // Signals are caught before start() binds anything: a SIGTERM during start-up (a client
    // that saw the port in the log) is handled once the output thread runs, never fatal.
    std::unique_ptr<boost::asio::signal_set> signals;
    std::function<void(const boost::system::error_code&, int)> on_signal;
    if (s.options.handle_signals) {
        signals = std::make_unique<boost::asio::signal_set>(s.io_out, SIGINT, SIGTERM, SIGHUP);
        on_signal = [this, &signals, &on_signal](const boost::system::error_code& ec, int sig) {
            if (ec) return;
            if (sig == SIGHUP) {
                spdlog::info("SIGHUP: reloading");
                reload();
                signals->async_wait(on_signal);
            } else {
                spdlog::info("{}: stopping", sig == SIGTERM ? "SIGTERM" : "SIGINT");
                stop();
            }
        };
        signals->async_wait(on_signal);
    }
    start();
    s.running = true;
    notify_ready();  // sockets are bound and the threads run
    {
        std::unique_lock<std::mutex> lock(s.stop_mutex);
        s.stop_cv.wait(lock, [&] { return s.stop_requested; });
    }
    if (signals)
        boost::asio::post(s.io_out, [&signals] {
            boost::system::error_code ignored;
            signals->cancel(ignored);
        });
    s.teardown();
    return kExitOk;
}

void Daemon::stop() {
    State& s = *state_;
    std::lock_guard<std::mutex> lock(s.stop_mutex);
    s.stop_requested = true;
    s.stop_cv.notify_all();
}

bool Daemon::wait_stopped(double timeout_s) {
    State& s = *state_;
    std::unique_lock<std::mutex> lock(s.stop_mutex);
    if (!s.started_threads) return true;
    return s.stop_cv.wait_for(lock, std::chrono::duration<double>(timeout_s),
                              [&] { return s.stopped; });
}

void Daemon::reload() { state_->reload_requested = true; }

uint16_t Daemon::tcp_port() const { return state_->tcp ? state_->tcp->port() : 0; }
uint16_t Daemon::http_port() const { return state_->http ? state_->http->port() : 0; }
uint16_t Daemon::lidar_port() const { return state_->lidar_rx ? state_->lidar_rx->port() : 0; }
uint16_t Daemon::imu_port() const { return state_->imu_rx ? state_->imu_rx->port() : lidar_port(); }

DaemonSnapshot Daemon::snapshot() const {
    State& s = *state_;
    const InputCounters in = s.input_counters();
    DaemonSnapshot d;
    d.lidar_packets = in.batcher.packets;
    d.imu_packets = in.imu_packets;
    d.filtered = in.filtered;
    d.scans_complete = in.batcher.complete_scans;
    d.scans_incomplete = in.batcher.incomplete_scans;
    d.scans_dropped = s.queue.dropped();
    const uint64_t cols = s.info.columns_per_packet > 0 ? s.info.columns_per_packet : 16;
    d.lost_packets = (in.batcher.lost_columns + cols - 1) / cols;
    d.late_packets = in.batcher.late_packets;
    d.bad_packets = ouster::bad_packets(in.batcher);
    d.frames_processed = s.frames_processed;
    d.clients = s.tcp ? s.tcp->counters().clients.load() : 0;
    d.replay_done = s.replay_done;
    return d;
}

}  // namespace persontrack::daemon
