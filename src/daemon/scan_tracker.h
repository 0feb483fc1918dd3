// Internal: one scan through the method, the same code for the live worker and the offline
// replay: LidarScan -> ScanPoints -> Pipeline -> TRACKS line.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "persontrack/ouster/lidar_scan.h"
#include "persontrack/ouster/sensor_info.h"
#include "persontrack/perception/frame_result.h"
#include "persontrack/perception/params.h"
#include "persontrack/perception/pipeline.h"
#include "persontrack/perception/point_lut.h"
#include "persontrack/perception/scan_points.h"

namespace persontrack::daemon {

// What the TRACKS line says about when: its "time" and "latency_ms".
struct FrameStamp {
    uint64_t time_ns = 0;
    double latency_ms = 0;
};

// Called once the scan is processed, with the processing time, to stamp the TRACKS line
// (live: host clock and scan-complete latency; offline: capture time and the pacing clock).
using StampFn = std::function<FrameStamp(double processing_s)>;

// Called with the result before its TRACKS line is made (the daemon's site frame and zones).
using PrepareFn = std::function<void(perception::FrameResult& result, const FrameStamp& stamp)>;

struct TrackedScan {
    perception::FrameResult result;
    std::string line;  // TRACKS line, no newline
    FrameStamp stamp;
    double processing_s = 0;  // make_scan_points + Pipeline::process
};

// The sensor's settings with the pipeline's frame period taken from its lidar mode, unless
// the config set it.
perception::PipelineParams params_for_sensor(perception::PipelineParams params,
                                             bool frame_period_from_sensor,
                                             const ouster::SensorInfo& info);

class ScanTracker {
public:
    ScanTracker(const ouster::SensorInfo& info, const perception::PipelineParams& params);

    // A scan of another size than the geometry cannot be projected: skip it.
    bool fits(const ouster::LidarScan& scan) const { return scan.w == lut_.w && scan.h == lut_.h; }
    TrackedScan track(const ouster::LidarScan& scan, const StampFn& stamp,
                      const PrepareFn& prepare = {});

    // New sensor geometry (metadata after a restart): forgets background and tracks.
    void set_geometry(const ouster::SensorInfo& info, const perception::PipelineParams& params);
    void set_params(const perception::PipelineParams& params);
    // Per-point labels (the pipeline's debug detail) for the live view, only while one looks.
    void set_labels(bool on);
    const perception::ScanPoints& points() const { return points_; }  // the last scan's
    void reset() { pipeline_.reset(); }
    // IMU samples between scans tell the pipeline that the sensor itself moves.
    void add_imu(const ouster::ImuSample& s) { pipeline_.add_imu(perception::imu_reading(s)); }

private:
    perception::PipelineParams params_;
    bool labels_ = false;
    perception::Pipeline pipeline_;
    perception::PointLut lut_;
    perception::ScanPoints points_;
};

}  // namespace persontrack::daemon
