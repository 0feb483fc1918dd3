// `persontrack fuse`: lines in (MQTT, TCP or files), fusion cycles, the fused stream out (file
// or stdout, MQTT), zones and counts on the fused tracks, STATUS once a second.
#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "persontrack/fusion/fusion.h"
#include "persontrack/fusion/inputs.h"
#include "persontrack/output/mqtt_sink.h"
#include "persontrack/zones/engine.h"

namespace persontrack::fusion {

struct FuseRunOptions {
    FuseParams params;
    std::string release;
    std::string out = "-";  // the fused stream as JSON lines; "-" stdout, "" nowhere
    std::optional<output::MqttSinkOptions> publish;  // and to the broker under its prefix
    std::string zones_file;
    double status_interval_s = 1.0, counts_interval_s = 60.0;
    std::map<std::string, zones::SitePose> poses;  // serial -> pose, for sensor-frame streams
    double duration_s = 0;                         // stop after this long (0: on a signal)
};

// The outputs and per-run state around a Fusion; the same for live and file runs.
class FuseRunner {
public:
    explicit FuseRunner(const FuseRunOptions& o);  // throws std::runtime_error for bad outputs
    ~FuseRunner();
    // One input line at host time now_s (steady seconds live; the line's time for files).
    void on_line(const InLine& line, double now_s);
    // Cycles due by now_s (a slow sensor's wait ran out), silence, STATUS, COUNTS.
    void tick(double now_s);
    const Fusion& fusion() const { return f_; }
    uint64_t cycles() const { return f_.cycles; }

    // Live: wall clock for line times; files: host time follows the lines' times.
    bool live = true;
    uint64_t dropped_in = 0;  // lines the input queue dropped (live)

private:
    void emit(double now_s);
    void write(const std::string& line);
    uint64_t host_ns(double now_s) const;
    void status(double now_s);
    std::vector<std::string> zones_cycle(FusedFrame& fr, uint64_t host_time_ns);

    FuseRunOptions o_;
    Fusion f_;
    struct Out;
    std::unique_ptr<Out> out_;
    double start_s_ = -1, next_status_s_ = 0, next_counts_s_ = 0, last_rx_s_ = 0;
    double wall0_s_ = 0, steady0_s_ = 0;
    uint64_t lines_in_ = 0, bad_lines_ = 0;
    std::vector<double> latencies_ms_;  // since the last STATUS
    double latency_max_ms_ = 0;
};

// Live: reads the queue until stop (or duration_s), returns an exit code.
int run_fuse_live(FuseRunner& runner, LineQueue& q, const std::atomic<bool>& stop,
                  double duration_s);
// Files: daemon or replay track files (SERIAL=PATH), merged in the order of their lines' `time`.
int run_fuse_files(FuseRunner& runner,
                   const std::vector<std::pair<std::string, std::string>>& files);

}  // namespace persontrack::fusion
