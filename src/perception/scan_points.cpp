// Decoded scan -> destaggered point image with per-pixel beam directions.
#include "persontrack/perception/scan_points.h"

#include <cmath>

namespace persontrack::perception {

void ScanPoints::resize(int width, int height) {
    w = width;
    h = height;
    const size_t n = size_t(w) * h;
    x.assign(n, 0.f);
    y.assign(n, 0.f);
    z.assign(n, 0.f);
    range_m.assign(n, 0.f);
    signal.assign(n, 0);
    reflectivity.assign(n, 0);
    dir_x.assign(n, 0.f);
    dir_y.assign(n, 0.f);
    dir_z.assign(n, 0.f);
}

void make_scan_points(const ouster::LidarScan& scan, const ouster::XYZLut& lut,
                      const std::vector<int>& pixel_shift_by_row, ScanPoints& out) {
    const int w = scan.w, h = scan.h;
    out.frame_id = scan.frame_id;
    out.sensor_time_ns = scan.sensor_time_ns();
    if (out.w != w || out.h != h || out.x.size() != size_t(w) * h) out.resize(w, h);
    const bool have_lut = lut.w == w && lut.h == h && lut.direction.size() == size_t(w) * h * 3;
    for (int r = 0; r < h; ++r) {
        const int shift = int(pixel_shift_by_row.size()) > r ? pixel_shift_by_row[r] : 0;
        const int s = ((shift % w) + w) % w;
        for (int c = 0; c < w; ++c) {
            const size_t src = size_t(r) * w + c;            // staggered
            const size_t dst = size_t(r) * w + (c + s) % w;  // destaggered (SDK convention)
            const uint32_t mm = scan.range.empty() ? 0 : scan.range[src];
            out.signal[dst] = scan.signal.empty() ? 0 : scan.signal[src];
            out.reflectivity[dst] = scan.reflectivity.empty() ? 0 : scan.reflectivity[src];
            if (!have_lut) {
                out.x[dst] = out.y[dst] = out.z[dst] = out.range_m[dst] = 0.f;
                continue;
            }
            const double* d = &lut.direction[src * 3];
            const double* o = &lut.offset[src * 3];
            const double dn = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            out.dir_x[dst] = float(d[0] / dn);
            out.dir_y[dst] = float(d[1] / dn);
            out.dir_z[dst] = float(d[2] / dn);
            if (mm == 0) {
                out.x[dst] = out.y[dst] = out.z[dst] = out.range_m[dst] = 0.f;
                continue;
            }
            const double px = mm * d[0] + o[0], py = mm * d[1] + o[1], pz = mm * d[2] + o[2];
            out.x[dst] = float(px);
            out.y[dst] = float(py);
            out.z[dst] = float(pz);
            out.range_m[dst] = float(std::sqrt(px * px + py * py + pz * pz));
        }
    }
}

}  // namespace persontrack::perception
