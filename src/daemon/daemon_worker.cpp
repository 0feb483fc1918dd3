// The pipeline worker: newest scan -> ScanTracker -> TRACKS line to every output; STATUS about
// once a period, ERROR lines, WATCHDOG=1 and SIGHUP reloads, all on this thread.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <memory>

#include "daemon_live.h"
#include "daemon_sinks.h"
#include "daemon_state.h"
#include "daemon_status.h"
#include "daemon_zones.h"
#include "persontrack/daemon/logging.h"
#include "persontrack/daemon/systemd_notify.h"
#include "persontrack/output/track_json.h"
#include "scan_tracker.h"

namespace persontrack::daemon {
namespace {

double ms_between(Steady::time_point a, Steady::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
}

Steady::duration status_period_of(const OutputConfig& o) {
    return std::chrono::duration_cast<Steady::duration>(
        std::chrono::duration<double>(o.status_interval_s));
}

// With a site the pipeline hands over sensor-frame tracks and the site pose levels them
// (docs/zones.md): pipeline.level.level_frame_tracks is for streams without a site.
perception::PipelineParams effective_params(const DaemonConfig& c, const ouster::SensorInfo& info) {
    perception::PipelineParams p = params_for_sensor(c.pipeline, !c.frame_period_set, info);
    if (c.site.set) p.level.level_frame_tracks = false;
    // Zones count a crossing made before the track's confirmation (docs/zones.md); the
    // tentative tracks are left out of TRACKS again unless the config asked for them.
    if (!c.zones.set.zones.empty()) p.report_tentative = true;
    return p;
}

}  // namespace

// The worker's own state and the steps of one turn of its loop (run()).
class Daemon::State::Worker {
public:
    explicit Worker(State& s)
        : s_(s),
          geometry_(current_info(s, generation_)),
          tracker_(geometry_, effective_params(s.config, geometry_)),
          status_period_(status_period_of(s.config.output)),
          next_status_(Steady::now() + status_period_),
          source_(s.options.replay_path.empty() ? "live" : "replay"),
          live_(s.http.get()) {
        try {
            sinks_.configure(s.config.output, s.version_now(), geometry_.prod_sn);
        } catch (const std::exception& e) {
            spdlog::error("output: {}", e.what());  // start() checked these; keep running without
        }
        zones_.configure(s.config, Steady::now());
        live_.status(daemon_status_line(status_inputs(Steady::now())), scene());
        if (s.config.site.set && s.config.pipeline.level.level_frame_tracks)
            spdlog::warn(
                "pipeline.level.level_frame_tracks: ignored with a site: tracks are in the site "
                "frame, levelled by site.pitch_deg/roll_deg or else the tilt estimate");
    }

    void run() {
        while (!s_.stopping) {
            ScanItem item;
            const bool got = s_.queue.pop(item, std::chrono::milliseconds(50));
            const auto now = Steady::now();
            pet_watchdog(now);
            if (s_.reload_requested.exchange(false)) reload(now);
            if (s_.reset_requested.exchange(false)) reset_for_input();
            send_pending_errors();
            if (got) process_scan(item);
            check_silence(now);
            if (now >= next_status_) send_status(now);
            sinks_.tick(now);
            send_counts(now);
            if (!got) stop_after_replay();
        }
        zones_.finish(host_ns());  // a clean stop loses nothing of the interval
        sinks_.flush();
    }

private:
    static ouster::SensorInfo current_info(State& s, uint64_t& generation) {
        std::lock_guard<std::mutex> lock(s.info_mutex);
        generation = s.info_generation;
        return s.info;
    }

    void emit(const std::string& line) {
        if (s_.tcp) s_.tcp->publish(line);
        sinks_.line(line);
    }
    std::string emit_error(const std::string& message) {
        std::string line = output::error_line(message, host_ns());
        emit(line);
        return line;
    }

    // A stuck pipeline stops these pings: systemd restarts us.
    void pet_watchdog(Steady::time_point now) {
        if (!watchdog_us_ || now < next_watchdog_) return;
        notify_watchdog();
        next_watchdog_ = now + std::chrono::microseconds(watchdog_us_);
    }

    // SIGHUP: pipeline and output settings from the file again; sensor.* needs a restart.
    void reload(Steady::time_point now) {
        notify_reloading();
        try {
            DaemonConfig fresh = load_config(s_.options.config_path, s_.options.overrides);
            check_mqtt_files(fresh);
            tracker_.set_params(effective_params(fresh, geometry_));
            if (s_.tcp)
                s_.tcp->set_limits(fresh.output.tcp.queue_lines,
                                   fresh.output.tcp.disconnect_dropped,
                                   fresh.output.tcp.max_clients);
            const std::string version =
                daemon_version_line(geometry_, fresh.pipeline.preset, s_.config.site, tilt_,
                                    fresh.pipeline.level.level_frame_tracks);
            sinks_.configure(fresh.output, version, geometry_.prod_sn);
            fresh.site = s_.config.site;  // the pose is a restart key
            zones_.configure(fresh, now);
            set_log_level(fresh.log.level);
            {  // new clients learn the preset now running
                std::lock_guard<std::mutex> lock(s_.version_mutex);
                s_.version = version;
            }
            report_ignored(fresh);  // s_.config keeps the running sensor.* to compare next time
            DaemonConfig& c = s_.config;
            c.pipeline = fresh.pipeline;
            c.frame_period_set = fresh.frame_period_set;
            c.output = fresh.output;
            c.log = fresh.log;
            c.zones = fresh.zones;
            status_period_ = status_period_of(c.output);
            next_status_ = std::min(next_status_, now + status_period_);
            spdlog::info("reloaded {} (pipeline and output settings; sensor.* needs a restart)",
                         fresh.source);
        } catch (const std::exception& e) {
            spdlog::error("reload failed, keeping the running settings: {}", e.what());
        }
        notify_ready();
    }

    // Keys only a restart applies: one line naming those the new file changes.
    void report_ignored(const DaemonConfig& fresh) {
        const std::vector<std::string> keys = restart_keys_changed(s_.config, fresh);
        if (keys.empty()) return;
        std::string list;
        for (const auto& k : keys) list += (list.empty() ? "" : ", ") + k;
        spdlog::warn(
            "reload: {} changed but only apply at a restart; still running with the old "
            "values",
            list);
    }

    // The input thread saw a sensor restart or the lidar mode fit the metadata again.
    void reset_for_input() {
        tracker_.reset();
        last_tracks_ = 0;
        spdlog::debug("background and tracks reset: sensor restart or lidar mode back in step");
    }

    // Errors the input thread found (metadata or lidar mode mismatch) go out from here.
    void send_pending_errors() {
        std::vector<std::string> errors;
        {
            std::lock_guard<std::mutex> lock(s_.errors_mutex);
            errors.swap(s_.pending_errors);
        }
        for (const auto& e : errors) emit_error(e);
    }

    // New metadata after a sensor restart: the scans of this generation use its geometry.
    void follow_geometry(uint64_t generation) {
        if (generation == generation_) return;
        geometry_ = current_info(s_, generation_);
        tilt_ = perception::Tilt{};  // estimated again with the new background
        tracker_.set_geometry(geometry_, effective_params(s_.config, geometry_));
        sinks_.set_version(s_.version_now());  // UDP and file readers learn the new sensor
        spdlog::debug("new sensor geometry {} {}: background and tracks reset", geometry_.prod_line,
                      geometry_.lidar_mode);
    }

    void process_scan(const ScanItem& item) {
        follow_geometry(item.generation);
        if (!tracker_.fits(item.scan)) return;
        feed_imu();
        tracker_.set_labels(live_.wants_labels());
        const TrackedScan t = tracker_.track(
            item.scan,
            [&](double) {
                const double latency = ms_between(item.complete, Steady::now());
                return FrameStamp{host_ns(), latency};
            },
            [&](perception::FrameResult& r, const FrameStamp& at) { zones_.apply(r, at.time_ns); });
        if (s_.tcp) s_.tcp->publish(t.line);
        sinks_.frame(t.result, t.line, t.stamp.time_ns, t.stamp.latency_ms);
        for (const auto& line : zones_.take_events()) emit(line);
        live_.frame(t.result, tracker_.points(), t.processing_s, t.stamp.latency_ms,
                    t.stamp.time_ns, scene());
        ++s_.frames_processed;
        pipeline_ms_.add(t.processing_s * 1e3);
        latency_.add(ms_between(item.complete, Steady::now()));
        last_tracks_ = static_cast<int>(t.result.tracks.size());
        last_background_ = t.result.background_ready;
        spdlog::debug(
            "frame {}: {} tracks, {} tentative, {} persons of {} objects, {} moving points, "
            "background {} ({} voxels), pipeline {:.2f} ms, latency {:.2f} ms",
            t.result.frame_id, t.result.tracks.size(), t.result.tentative.size(), t.result.persons,
            t.result.objects, t.result.moving_points,
            t.result.background_ready ? "ready" : "building", t.result.background_voxels,
            t.processing_s * 1e3, t.stamp.latency_ms);
        report_view_motion(t.result);
        report_tilt(t.result);
    }

    // A new tilt estimate (a background was built): VERSION says it, to new clients, UDP and
    // the file. While the view moves there is none; the last one stands.
    void report_tilt(const perception::FrameResult& r) {
        if (r.view_moving || r.tilt.source == perception::TiltSource::None) return;
        const perception::Tilt& t = r.tilt;
        if (t.source == tilt_.source && t.applied == tilt_.applied &&
            std::fabs(t.pitch_deg - tilt_.pitch_deg) < 0.05f &&
            std::fabs(t.roll_deg - tilt_.roll_deg) < 0.05f)
            return;
        tilt_ = t;
        const std::string version =
            daemon_version_line(geometry_, s_.config.pipeline.preset, s_.config.site, tilt_,
                                s_.config.pipeline.level.level_frame_tracks);
        {
            std::lock_guard<std::mutex> lock(s_.version_mutex);
            s_.version = version;
        }
        sinks_.set_version(version);
        spdlog::info("sensor tilt from the {}: pitch {:.2f} deg, roll {:.2f} deg{}",
                     perception::to_string(t.source), t.pitch_deg, t.roll_deg,
                     t.applied ? " (levelled)" : " (taken as level)");
    }

    // The IMU samples that arrived since the last scan, for the pipeline's view-motion check.
    void feed_imu() {
        std::vector<ouster::ImuSample> samples;
        {
            std::lock_guard<std::mutex> lock(s_.input_mutex);
            samples.swap(s_.imu_samples);
        }
        for (const auto& smp : samples) tracker_.add_imu(smp);
    }

    // The sensor was bumped or moves: an ERROR line to clients when it starts, a log line
    // (rate-limited), and one when the view is still again and the background was rebuilt.
    void report_view_motion(const perception::FrameResult& r) {
        view_moves_ = r.view_moves;
        if (r.view_moving == view_moving_) return;
        view_moving_ = r.view_moving;
        if (view_moving_) {
            const std::string msg =
                "sensor moved: its view no longer matches the background; no "
                "tracks until it is still again";
            log_limited(spdlog::level::warn, "view-moving", msg);
            emit_error(msg);
        } else {
            log_limited(spdlog::level::info, "view-still",
                        "sensor view is still again: background rebuilt, tracking resumes");
        }
    }

    int64_t since_last_packet_ns(Steady::time_point now) const {
        return std::chrono::duration_cast<std::chrono::nanoseconds>(now.time_since_epoch())
                   .count() -
               s_.last_packet_ns.load();
    }

    // No lidar packet for sensor.no_data_timeout_s: one ERROR line, which clients connecting
    // later get too; the tracks end (no person is claimed on stale data) and the background is
    // rebuilt from the first scan once data is back (the sensor may have been moved meanwhile).
    void check_silence(Steady::time_point now) {
        const int64_t since_ns = since_last_packet_ns(now);
        const bool silent =
            since_ns > static_cast<int64_t>(s_.config.sensor.no_data_timeout_s * 1e9);
        if (silent && !no_data_reported_ && !s_.replay_done) {
            // The timeout that passed: "2 s" by default, "0.5 s" when set below a second.
            const std::string msg = fmt::format("no data from the sensor for {:g} s",
                                                s_.config.sensor.no_data_timeout_s);
            log_limited(spdlog::level::warn, "no-data", msg + "; tracks ended");
            s_.set_condition("no_data", emit_error(msg));
            tracker_.reset();
            last_tracks_ = 0;
            no_data_reported_ = true;
        } else if (!silent && no_data_reported_) {
            log_limited(spdlog::level::info, "data-back",
                        "sensor data is back; background and tracks start afresh");
            s_.clear_condition("no_data");
            no_data_reported_ = false;
        }
    }

    StatusInputs status_inputs(Steady::time_point now) {
        StatusInputs st;
        st.host_time_ns = host_ns();
        st.uptime_s = std::chrono::duration<double>(now - s_.started).count();
        st.input = s_.input_counters();
        st.frames_processed = s_.frames_processed;
        st.scans_dropped = s_.queue.dropped();
        st.latency_ms_mean = latency_.mean();
        st.latency_ms_max = latency_.max();
        st.pipeline_ms_median = pipeline_ms_.median();
        st.pipeline_ms_max = pipeline_ms_.max();
        st.tracks = last_tracks_;
        st.background_ready = last_background_;
        st.view_moving = view_moving_;
        st.view_moves = view_moves_;
        st.tilt = tilt_;
        st.columns_per_packet = geometry_.columns_per_packet;
        st.timestamp_mode = geometry_.timestamp_mode;
        st.source = source_;
        st.last_packet_age_s = static_cast<double>(since_last_packet_ns(now)) * 1e-9;
        if (s_.tcp) {
            st.clients = s_.tcp->counters().clients;
            st.clients_dropped_lines = s_.tcp->counters().dropped_lines;
        }
        st.mqtt = sinks_.mqtt_counters();
        if (s_.http) st.http = s_.http->counters();
        st.zone_store = zones_.store_counters();
        return st;
    }

    void send_status(Steady::time_point now) {
        next_status_ = now + status_period_;
        const StatusInputs st = status_inputs(now);
        const std::string line = daemon_status_line(st);
        emit(line);
        live_.status(line, scene());
        notify_status("frames " + std::to_string(st.frames_processed) + ", tracks " +
                      std::to_string(st.tracks) + ", clients " + std::to_string(st.clients) +
                      ", pipeline median " + std::to_string(st.pipeline_ms_median).substr(0, 5) +
                      " ms");
        latency_.clear();
        pipeline_ms_.clear();
    }

    // COUNTS every output.counts_interval_s when zones are set.
    void send_counts(Steady::time_point now) {
        const std::string line = zones_.tick(now, host_ns());
        if (!line.empty()) emit(line);
    }

    // --exit-after-replay: stop once the capture has ended and every scan is through.
    void stop_after_replay() {
        if (!s_.replay_done || !s_.options.exit_after_replay || s_.queue.size() != 0) return;
        std::lock_guard<std::mutex> lock(s_.stop_mutex);
        s_.stop_requested = true;
        s_.stop_cv.notify_all();
    }

    LiveScene scene() const { return {geometry_, tilt_, s_.config.site, zones_}; }

    State& s_;
    uint64_t generation_ = 0;
    ouster::SensorInfo geometry_;
    ScanTracker tracker_;
    bool view_moving_ = false;
    int view_moves_ = 0;
    perception::Tilt tilt_;  // the last estimate the pipeline reported
    Sinks sinks_;
    ZoneOutput zones_;
    const uint64_t watchdog_us_ = watchdog_interval_us();
    Steady::time_point next_watchdog_ = Steady::now();
    Steady::duration status_period_;
    Steady::time_point next_status_;
    Window latency_, pipeline_ms_;
    int last_tracks_ = 0;
    bool last_background_ = false;
    bool no_data_reported_ = false;
    const std::string source_;
    LiveView live_;
};

void Daemon::State::post_error(const std::string& message) {
    std::lock_guard<std::mutex> lock(errors_mutex);
    if (pending_errors.size() < 16) pending_errors.push_back(message);
}

InputCounters Daemon::State::input_counters() {
    std::lock_guard<std::mutex> lock(input_mutex);
    return input;
}

void Daemon::State::worker_loop() { Worker(*this).run(); }

}  // namespace persontrack::daemon
