// The sensor's point geometry in float and destaggered order (point_lut.h), from the SDK's LUT.
#include "persontrack/perception/point_lut.h"

#include <atomic>
#include <cmath>

#include "persontrack/ouster/xyz_lut.h"

namespace persontrack::perception {

namespace {

uint64_t next_lut_id() {
    static std::atomic<uint64_t> last{0};
    return ++last;
}

void size_lut(PointLut& p, int w, int h) {
    const size_t n = size_t(w) * h;
    p.w = w;
    p.h = h;
    for (auto* v : {&p.dir_x, &p.dir_y, &p.dir_z}) v->assign(n, 0.f);
    for (auto* v : {&p.per_count_x, &p.per_count_y, &p.per_count_z}) v->assign(n, 0.0);
    for (auto* v : {&p.origin_x, &p.origin_y, &p.origin_z}) v->assign(size_t(w), 0.0);
}

}  // namespace

PointLut make_point_lut(const ouster::SensorInfo& info) {
    const ouster::XYZLut lut = ouster::make_xyz_lut(info);
    PointLut p;
    const int w = lut.w, h = lut.h;
    p.w = w;  // the mode, also when the metadata lacks beam angles (id stays 0: no points)
    p.h = h;
    if (w <= 0 || h <= 0 || lut.direction.size() != size_t(w) * h * 3) return p;
    size_lut(p, w, h);
    p.id = next_lut_id();
    const double bd = ouster::beam_offset_mm(info);
    p.beam_offset_counts = bd;
    p.shift_by_row.assign(size_t(h), 0);
    for (int r = 0; r < h; ++r) {
        const int shift = int(info.pixel_shift_by_row.size()) > r ? info.pixel_shift_by_row[r] : 0;
        const int s = ((shift % w) + w) % w;
        p.shift_by_row[size_t(r)] = s;
        for (int c = 0; c < w; ++c) {
            const size_t src = size_t(r) * w + c, dst = size_t(r) * w + (c + s) % w;
            const double* d = &lut.direction[src * 3];
            const double dn = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            p.dir_x[dst] = float(d[0] / dn);
            p.dir_y[dst] = float(d[1] / dn);
            p.dir_z[dst] = float(d[2] / dn);
            p.per_count_x[dst] = d[0];
            p.per_count_y[dst] = d[1];
            p.per_count_z[dst] = d[2];
        }
    }
    // The origin does not depend on the beam (row): row 0's offset + bd * direction gives it.
    for (int c = 0; c < w; ++c) {
        const double* d = &lut.direction[size_t(c) * 3];
        const double* o = &lut.offset[size_t(c) * 3];
        p.origin_x[size_t(c)] = o[0] + bd * d[0];
        p.origin_y[size_t(c)] = o[1] + bd * d[1];
        p.origin_z[size_t(c)] = o[2] + bd * d[2];
    }
    return p;
}

}  // namespace persontrack::perception
