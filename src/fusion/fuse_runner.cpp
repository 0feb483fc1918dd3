// The fusion's run: input lines to the Fusion, cycles to the fused stream, zones, STATUS.
#include "persontrack/fusion/fuse_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>

#include "persontrack/fusion/fused_json.h"
#include "persontrack/output/track_json.h"
#include "persontrack/zones/zone_json.h"
#include "persontrack/zones/zones.h"

namespace persontrack::fusion {

struct FuseRunner::Out {
    std::ofstream file;
    bool to_stdout = false;
    std::unique_ptr<output::MqttSink> mqtt;
    bool zones = false;
    zones::ZoneSet zone_set;
    zones::ZoneState zone_state;
};

namespace {

double wall_now_s() {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}

double median_of(std::vector<double> v) {
    if (v.empty()) return 0;
    std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
    return v[v.size() / 2];
}

}  // namespace

FuseRunner::FuseRunner(const FuseRunOptions& o) : o_(o), f_(make_fusion(o.params)), out_(new Out) {
    if (o_.out == "-") {
        out_->to_stdout = true;
    } else if (!o_.out.empty()) {
        out_->file.open(o_.out, std::ios::binary | std::ios::trunc);
        if (!out_->file) throw std::runtime_error(o_.out + ": cannot be written");
    }
    if (!o_.zones_file.empty()) {
        out_->zone_set = zones::load_zones(o_.zones_file);
        out_->zone_state = zones::make_state(out_->zone_set);
        out_->zones = true;
    }
    if (o_.publish) out_->mqtt = std::make_unique<output::MqttSink>(*o_.publish);
    wall0_s_ = wall_now_s();
    steady0_s_ = steady_now_s();
}

FuseRunner::~FuseRunner() = default;

uint64_t FuseRunner::host_ns(double now_s) const {
    const double unix_s = live ? wall0_s_ + (now_s - steady0_s_) : now_s;
    return uint64_t(std::llround(std::max(0.0, unix_s) * 1e9));
}

void FuseRunner::write(const std::string& line) {
    if (out_->to_stdout) {
        std::cout << line << '\n';
        if (live) std::cout.flush();
    } else if (out_->file.is_open()) {
        out_->file << line << '\n';
        if (live) out_->file.flush();
    }
    if (out_->mqtt) out_->mqtt->publish_line(line);
}

void FuseRunner::on_line(const InLine& l, double now_s) {
    if (start_s_ < 0) {
        start_s_ = now_s;
        next_status_s_ = now_s + o_.status_interval_s;
        next_counts_s_ = now_s + o_.counts_interval_s;
        write(fused_version_line(o_.release));
    }
    ++lines_in_;
    const LineKind kind = line_kind(l.text);
    if (kind == LineKind::Bad) {
        ++bad_lines_;
        ++f_.sensors[l.source].bad_lines;
        return;
    }
    if (kind == LineKind::Offline) return on_offline(f_, l.source, now_s);
    if (kind == LineKind::Version) {
        SensorVersion v;
        if (!parse_version(l.text, v)) return void(++bad_lines_);
        if (const auto it = o_.poses.find(v.serial); it != o_.poses.end() && v.frame != "site")
            v.pose = it->second, v.has_pose = true;
        return on_version(f_, l.source, v, now_s);
    }
    if (kind != LineKind::Tracks || l.topic == "status") return;
    SensorFrame frame;
    if (!parse_tracks(l.text, frame)) return void(++bad_lines_);
    if (!on_tracks(f_, l.source, std::move(frame), now_s)) return;
    last_rx_s_ = live ? l.rx_s : now_s;
    if (cycle_ready(f_, now_s)) emit(now_s);
}

std::vector<std::string> FuseRunner::zones_cycle(FusedFrame& fr, uint64_t host_time_ns) {
    std::vector<zones::TrackPoint> points;
    for (const auto& t : fr.tracks) points.push_back({t.id, t.x, t.y, t.z, t.confirmed});
    const std::vector<bool> keep = zones::reported(out_->zone_set, out_->zone_state, points);
    std::vector<FusedTrack> kept;
    std::vector<zones::TrackPoint> kept_points;
    for (size_t i = 0; i < points.size(); ++i)
        if (keep[i]) kept.push_back(fr.tracks[i]), kept_points.push_back(points[i]);
    fr.tracks = std::move(kept);
    const zones::FrameRef at{uint32_t(fr.cycle), host_time_ns, host_time_ns};
    std::vector<std::string> lines;
    for (const auto& e :
         zones::update(out_->zone_set, out_->zone_state, host_time_ns * 1e-9, kept_points))
        lines.push_back(zones::zone_line(out_->zone_set, e, at));
    return lines;
}

void FuseRunner::emit(double now_s) {
    FusedFrame fr = fuse(f_, now_s);
    const uint64_t ns = host_ns(now_s);
    std::vector<std::string> zone_lines;
    if (out_->zones) zone_lines = zones_cycle(fr, ns);
    const double latency_ms = live ? (steady_now_s() - last_rx_s_) * 1e3 : 0.0;
    write(fused_tracks_line(fr, ns, latency_ms));
    for (const auto& line : zone_lines) write(line);  // after their TRACKS line, as the daemon's
    latencies_ms_.push_back(latency_ms);
    latency_max_ms_ = std::max(latency_max_ms_, latency_ms);
}

void FuseRunner::status(double now_s) {
    FuseCounters c;
    c.uptime_s = now_s - start_s_;
    c.lines_in = lines_in_;
    c.bad_lines = bad_lines_ + dropped_in;
    c.cycles = f_.cycles;
    c.latency_ms_median = median_of(latencies_ms_);
    c.latency_ms_max = latency_max_ms_;
    latencies_ms_.clear();
    latency_max_ms_ = 0;
    write(fused_status_line(f_, c, host_ns(now_s), now_s));
}

void FuseRunner::tick(double now_s) {
    if (start_s_ < 0) return;  // nothing received yet
    if (cycle_ready(f_, now_s)) emit(now_s);
    for (const auto& key : check_silence(f_, now_s))
        write(output::error_line(
            "sensor " + f_.sensors[key].serial + " (" + key + ") silent: its tracks end",
            host_ns(now_s)));
    if (now_s >= next_status_s_) {
        next_status_s_ = now_s + o_.status_interval_s;
        status(now_s);
    }
    if (out_->zones && now_s >= next_counts_s_) {
        const double interval = o_.counts_interval_s;
        next_counts_s_ = now_s + interval;
        write(zones::counts_line(out_->zone_set, out_->zone_state, host_ns(now_s), interval));
        zones::next_interval(out_->zone_state);
    }
}

int run_fuse_live(FuseRunner& runner, LineQueue& q, const std::atomic<bool>& stop,
                  double duration_s) {
    const double t0 = steady_now_s();
    while (!stop.load()) {
        if (duration_s > 0 && steady_now_s() - t0 >= duration_s) break;
        // 5 ms: how late a cycle waiting for a silent sensor may run; lines wake it at once.
        for (const auto& l : q.take(0.005)) runner.on_line(l, l.rx_s);
        runner.dropped_in = q.dropped();
        runner.tick(steady_now_s());
    }
    return 0;
}

}  // namespace persontrack::fusion
