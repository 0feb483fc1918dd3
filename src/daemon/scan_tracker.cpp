// One scan through the method for the worker and the offline replay alike (scan_tracker.h).
#include "scan_tracker.h"

#include <chrono>

#include "persontrack/output/track_json.h"

namespace persontrack::daemon {

perception::PipelineParams params_for_sensor(perception::PipelineParams params,
                                             bool frame_period_from_sensor,
                                             const ouster::SensorInfo& info) {
    if (frame_period_from_sensor && info.frames_per_second > 0)
        params.frame_period_s = 1.0f / static_cast<float>(info.frames_per_second);
    return params;
}

ScanTracker::ScanTracker(const ouster::SensorInfo& info, const perception::PipelineParams& params)
    : params_(params), pipeline_(params), lut_(perception::make_point_lut(info)) {}

TrackedScan ScanTracker::track(const ouster::LidarScan& scan, const StampFn& stamp,
                               const PrepareFn& prepare) {
    using Steady = std::chrono::steady_clock;
    const auto t0 = Steady::now();
    perception::make_scan_points(scan, lut_, points_);
    TrackedScan out;
    out.result = pipeline_.process(points_);
    out.processing_s = std::chrono::duration<double>(Steady::now() - t0).count();
    out.stamp = stamp(out.processing_s);
    if (prepare) prepare(out.result, out.stamp);
    out.line = output::tracks_line(out.result, out.stamp.time_ns, out.stamp.latency_ms);
    return out;
}

void ScanTracker::set_geometry(const ouster::SensorInfo& info,
                               const perception::PipelineParams& params) {
    lut_ = perception::make_point_lut(info);
    pipeline_.reset();
    set_params(params);
}

void ScanTracker::set_params(const perception::PipelineParams& params) {
    params_ = params;
    perception::PipelineParams p = params;
    p.debug = params.debug || labels_;
    pipeline_.set_params(p);
}

void ScanTracker::set_labels(bool on) {
    if (on == labels_) return;
    labels_ = on;
    set_params(params_);
}

}  // namespace persontrack::daemon
