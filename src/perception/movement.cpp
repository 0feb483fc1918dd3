// Moving points: off the background model, or inside a track's predicted ROI.
#include "persontrack/perception/movement.h"

#include <algorithm>
#include <cmath>

#include "persontrack/perception/background_scan.h"

namespace persontrack::perception {

namespace {

void add_roi(const ScanPoints& scan, const ScanGeometry& geom, const BackgroundModel& model,
             const RoiSphere& roi, const PipelineParams& p, MovingPoints& m) {
    const float dist = roi.centre.norm();
    if (dist <= 0) return;
    const float half = cone_half_angle(roi.radius, dist);
    const float el = geom.elevation_of(roi.centre);
    const int col = geom.col_of(geom.azimuth_of(roi.centre));
    int r0, r1;
    geom.rows_within(el, half, r0, r1);
    const int hc = geom.col_half_window(half, el);
    const float rad2 = roi.radius * roi.radius;
    for (int r = r0; r <= r1; ++r)
        for (int dc = -hc; dc <= hc; ++dc) {
            int c = (col + dc) % scan.w;
            c += c < 0 ? scan.w : 0;
            const size_t px = size_t(r) * scan.w + c;
            const float range = scan.range_m[px];
            if (m.flags[px] || range < p.voxel.min_range) continue;
            const Eigen::Vector3f q(scan.x[px], scan.y[px], scan.z[px]);
            if ((q - roi.centre).squaredNorm() > rad2) continue;
            if (p.roi_skip_background_surface) {
                const float surface = model.surface_range(int(px));
                if (surface > 0 && range > surface - p.roi_surface_margin) continue;
            }
            m.flags[px] = 1;
            m.pixels.push_back(int(px));
        }
}

}  // namespace

MovingPoints detect_moving(const ScanPoints& scan, const ScanGeometry& geom,
                           const BackgroundModel& model, const std::vector<RoiSphere>& rois,
                           const PipelineParams& p) {
    const size_t n = size_t(scan.w) * scan.h;
    MovingPoints m;
    m.flags.assign(n, 0);
    find_moving_pixels(scan.range_m.data(), model.slots(), n, p.voxel.min_range, m.flags.data(),
                       m.pixels);
    for (const auto& roi : rois) add_roi(scan, geom, model, roi, p, m);
    return m;
}

}  // namespace persontrack::perception
