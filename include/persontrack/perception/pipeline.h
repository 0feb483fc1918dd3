// The thesis's pipeline (Figure 4.1): movement detection + predicted ROIs -> voxelization ->
// segmentation -> classification -> tracking. No sockets, files or threads.
#pragma once

#include <memory>

#include "persontrack/perception/frame_result.h"
#include "persontrack/perception/params.h"
#include "persontrack/perception/scan_points.h"

namespace persontrack::perception {

class Pipeline {
public:
    explicit Pipeline(const PipelineParams& params);
    ~Pipeline();
    Pipeline(Pipeline&&) noexcept;
    Pipeline& operator=(Pipeline&&) noexcept;

    FrameResult process(const ScanPoints& scan);
    // An IMU sample, in arrival order between scans: it helps tell that the sensor moves.
    void add_imu(const ImuReading& reading);
    // Takes new settings (SIGHUP); keeps tracks and the background model where possible.
    void set_params(const PipelineParams& params);
    // Forgets background and tracks (sensor restart).
    void reset();
    // The floor's height (perception frame, m) read at the model's creation scan (NaN: no
    // floor found, 0 before that scan).
    float floor_z() const;

private:
    struct Impl;  // the modules and what they keep between scans (pipeline.cpp)
    std::unique_ptr<Impl> impl_;
};

}  // namespace persontrack::perception
