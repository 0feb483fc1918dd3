// Internal: the worker's live view (docs/live-view.md). Every scan: timings into the /metrics
// histograms and the tracks' trails; when a viewer is connected and one is due (max_fps), the
// scan as one JSON frame for the WebSocket. At STATUS time the /metrics text is rebuilt.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <utility>

#include "daemon_zones.h"
#include "persontrack/daemon/config.h"
#include "persontrack/ouster/sensor_info.h"
#include "persontrack/output/http_server.h"
#include "persontrack/output/prometheus.h"
#include "persontrack/perception/frame_result.h"
#include "persontrack/perception/scan_points.h"

namespace persontrack::daemon {

// What a frame says besides the scan: the sensor, its tilt, the site pose, the zones.
struct LiveScene {
    const ouster::SensorInfo& sensor;
    const perception::Tilt& tilt;
    const SiteConfig& site;
    const ZoneOutput& zones;
};

// Timings of the scans since the start, for the /metrics histograms.
struct LiveTimings {
    output::Histogram pipeline, latency;
    std::map<std::string, output::Histogram> stages;  // voxelize, background, ...
};

class LiveView {
public:
    using Clock = std::chrono::steady_clock;
    explicit LiveView(output::HttpServer* server);  // nullptr: output.http.listen is off

    // The pipeline labels points (its debug detail) only while a viewer looks.
    bool wants_labels() const { return server_ && server_->has_viewers(); }
    void frame(const perception::FrameResult& r, const perception::ScanPoints& points,
               double processing_s, double latency_ms, uint64_t time_ns, const LiveScene& scene);
    // A STATUS line went out: the figures for the page, the /metrics text rebuilt.
    void status(const std::string& status_json, const LiveScene& scene);

private:
    void update_trails(const perception::FrameResult& r);

    output::HttpServer* server_;
    LiveTimings timings_;
    std::map<uint32_t, std::deque<std::pair<float, float>>> trails_;
    std::string status_json_ = "{}";
    Clock::time_point next_frame_{};
};

// The frame a viewer gets (docs/live-view.md, "The frame").
std::string live_frame_json(const perception::FrameResult& r, const perception::ScanPoints& points,
                            const std::map<uint32_t, std::deque<std::pair<float, float>>>& trails,
                            uint64_t time_ns, const std::string& status_json,
                            const LiveScene& scene);
// GET /metrics without the server's own counters: STATUS, zones, timings (daemon_metrics.cpp).
std::string daemon_metrics_text(const std::string& status_json, const LiveTimings& timings,
                                const LiveScene& scene);
LiveTimings make_live_timings();

}  // namespace persontrack::daemon
