// The pipeline worker: newest scan -> ScanPoints -> Pipeline -> TRACKS line to every output;
// STATUS about once a period, ERROR lines, WATCHDOG=1 and SIGHUP reloads, all on this thread.
#include <spdlog/spdlog.h>

#include <chrono>
#include <memory>

#include "daemon_state.h"
#include "daemon_status.h"
#include "persontrack/daemon/logging.h"
#include "persontrack/daemon/systemd_notify.h"
#include "persontrack/ouster/xyz_lut.h"
#include "persontrack/output/file_sink.h"
#include "persontrack/output/track_json.h"
#include "persontrack/output/udp_publisher.h"
#include "persontrack/perception/pipeline.h"
#include "persontrack/perception/scan_points.h"

namespace persontrack::daemon {
namespace {

uint64_t host_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::system_clock::now().time_since_epoch())
        .count();
}

double ms_between(Steady::time_point a, Steady::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
}

perception::PipelineParams effective_params(const DaemonConfig& c, const ouster::SensorInfo& info) {
    perception::PipelineParams p = c.pipeline;
    if (!c.frame_period_set && info.frames_per_second > 0)
        p.frame_period_s = 1.0f / static_cast<float>(info.frames_per_second);
    return p;
}

// The line outputs other than TCP; rebuilt on reload when their settings change.
struct Sinks {
    std::unique_ptr<output::UdpPublisher> udp;
    std::unique_ptr<output::FileSink> file;
    UdpConfig udp_config;
    FileConfig file_config;

    void configure(const OutputConfig& o) {
        if (!udp || o.udp.destinations != udp_config.destinations ||
            o.udp.max_datagram_bytes != udp_config.max_datagram_bytes ||
            o.udp.multicast_ttl != udp_config.multicast_ttl) {
            udp = std::make_unique<output::UdpPublisher>(output::UdpPublisherOptions{
                o.udp.destinations, static_cast<size_t>(o.udp.max_datagram_bytes),
                o.udp.multicast_ttl});
            udp_config = o.udp;
        }
        if (o.file.path != file_config.path || o.file.max_bytes != file_config.max_bytes ||
            o.file.keep != file_config.keep) {
            file.reset();
            if (!o.file.path.empty())
                file = std::make_unique<output::FileSink>(
                    output::FileSinkOptions{o.file.path, o.file.max_bytes, o.file.keep});
            file_config = o.file;
        }
    }
};

}  // namespace

void Daemon::State::post_error(const std::string& message) {
    std::lock_guard<std::mutex> lock(errors_mutex);
    if (pending_errors.size() < 16) pending_errors.push_back(message);
}

InputCounters Daemon::State::input_counters() {
    std::lock_guard<std::mutex> lock(input_mutex);
    return input;
}

void Daemon::State::worker_loop() {
    ouster::SensorInfo geometry;
    uint64_t generation = 0;
    {
        std::lock_guard<std::mutex> lock(info_mutex);
        geometry = info;
        generation = info_generation;
    }
    perception::Pipeline pipeline(effective_params(config, geometry));
    ouster::XYZLut lut = ouster::make_xyz_lut(geometry);
    perception::ScanPoints points;
    Sinks sinks;
    try {
        sinks.configure(config.output);
    } catch (const std::exception& e) {
        spdlog::error("output: {}", e.what());  // start() checked these; keep running without
    }

    const auto watchdog_us = watchdog_interval_us();
    auto next_watchdog = Steady::now();
    auto period_of = [](const OutputConfig& o) {
        return std::chrono::duration_cast<Steady::duration>(
            std::chrono::duration<double>(o.status_interval_s));
    };
    auto status_period = period_of(config.output);
    auto next_status = Steady::now() + status_period;
    Window latency, pipeline_ms;
    int last_tracks = 0;
    bool last_background = false;
    bool no_data_reported = false;
    const std::string source = options.replay_path.empty() ? "live" : "replay";

    auto emit = [&](const std::string& line) {
        if (tcp) tcp->publish(line);
        if (sinks.udp) sinks.udp->send_line(line);
        if (sinks.file) sinks.file->write(line);
    };
    auto emit_error = [&](const std::string& message) {
        emit(output::error_line(message, host_ns()));
    };

    while (!stopping) {
        ScanItem item;
        const bool got = queue.pop(item, std::chrono::milliseconds(50));
        const auto now = Steady::now();
        if (watchdog_us &&
            now >= next_watchdog) {  // a stuck pipeline stops these: systemd restarts us
            notify_watchdog();
            next_watchdog = now + std::chrono::microseconds(watchdog_us);
        }
        if (reload_requested.exchange(false)) {
            notify_reloading();
            try {
                DaemonConfig fresh = load_config(options.config_path, options.overrides);
                pipeline.set_params(effective_params(fresh, geometry));
                if (tcp)
                    tcp->set_limits(fresh.output.tcp.queue_lines,
                                    fresh.output.tcp.disconnect_dropped,
                                    fresh.output.tcp.max_clients);
                sinks.configure(fresh.output);
                set_log_level(fresh.log.level);
                config.pipeline = fresh.pipeline;
                config.frame_period_set = fresh.frame_period_set;
                config.output = fresh.output;
                config.log = fresh.log;
                status_period = period_of(config.output);
                {  // new clients learn the preset now running
                    std::lock_guard<std::mutex> lock(version_mutex);
                    version = daemon_version_line(geometry, config.pipeline.preset);
                }
                next_status = std::min(next_status, now + status_period);
                spdlog::info("reloaded {} (pipeline and output settings; sensor.* needs a restart)",
                             fresh.source);
            } catch (const std::exception& e) {
                spdlog::error("reload failed, keeping the running settings: {}", e.what());
            }
            notify_ready();
        }
        if (reset_requested.exchange(false)) pipeline.reset();
        {
            std::vector<std::string> errors;
            {
                std::lock_guard<std::mutex> lock(errors_mutex);
                errors.swap(pending_errors);
            }
            for (const auto& e : errors) emit_error(e);
        }
        if (got) {
            if (item.generation != generation) {  // new metadata after a sensor restart
                std::lock_guard<std::mutex> lock(info_mutex);
                geometry = info;
                generation = info_generation;
                lut = ouster::make_xyz_lut(geometry);
                pipeline.reset();
                pipeline.set_params(effective_params(config, geometry));
            }
            if (item.scan.w == lut.w && item.scan.h == lut.h) {
                const auto t0 = Steady::now();
                perception::make_scan_points(item.scan, lut, geometry.pixel_shift_by_row, points);
                const perception::FrameResult result = pipeline.process(points);
                const auto t1 = Steady::now();
                const double lat = ms_between(item.complete, t1);
                const uint64_t t_host = host_ns();
                const std::string line = output::tracks_line(result, t_host, lat);
                if (tcp) tcp->publish(line);
                if (sinks.file) sinks.file->write(line);
                if (sinks.udp) sinks.udp->send_frame(result, t_host, lat);
                if (sinks.file) sinks.file->flush();
                ++frames_processed;
                pipeline_ms.add(ms_between(t0, t1));
                latency.add(ms_between(item.complete, Steady::now()));
                last_tracks = static_cast<int>(result.tracks.size());
                last_background = result.background_ready;
            }
        }
        const int64_t since_ns =
            std::chrono::duration_cast<std::chrono::nanoseconds>(now.time_since_epoch()).count() -
            last_packet_ns.load();
        const bool silent = since_ns > static_cast<int64_t>(config.sensor.no_data_timeout_s * 1e9);
        if (silent && !no_data_reported && !replay_done) {
            const std::string msg = "no data from the sensor for " +
                                    std::to_string(static_cast<int>(since_ns / 1000000000)) + " s";
            spdlog::warn("{}", msg);
            emit_error(msg);
            no_data_reported = true;
        } else if (!silent && no_data_reported) {
            spdlog::info("sensor data is back");
            no_data_reported = false;
        }
        if (now >= next_status) {
            next_status = now + status_period;
            StatusInputs s;
            s.host_time_ns = host_ns();
            s.uptime_s = std::chrono::duration<double>(now - started).count();
            s.input = input_counters();
            s.frames_processed = frames_processed;
            s.scans_dropped = queue.dropped();
            s.latency_ms_mean = latency.mean();
            s.latency_ms_max = latency.max();
            s.pipeline_ms_median = pipeline_ms.median();
            s.pipeline_ms_max = pipeline_ms.max();
            s.tracks = last_tracks;
            s.background_ready = last_background;
            s.columns_per_packet = geometry.columns_per_packet;
            s.timestamp_mode = geometry.timestamp_mode;
            s.source = source;
            if (tcp) {
                s.clients = tcp->counters().clients;
                s.clients_dropped_lines = tcp->counters().dropped_lines;
            }
            emit(daemon_status_line(s));
            notify_status("frames " + std::to_string(s.frames_processed) + ", tracks " +
                          std::to_string(s.tracks) + ", clients " + std::to_string(s.clients) +
                          ", pipeline median " + std::to_string(s.pipeline_ms_median).substr(0, 5) +
                          " ms");
            latency.clear();
            pipeline_ms.clear();
        }
        if (replay_done && options.exit_after_replay && queue.size() == 0 && !got) {
            std::lock_guard<std::mutex> lock(stop_mutex);
            stop_requested = true;
            stop_cv.notify_all();
        }
    }
    if (sinks.file) sinks.file->flush();
}

}  // namespace persontrack::daemon
