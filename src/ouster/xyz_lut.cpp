// The SDK's make_xyz_lut (ouster_client lidar_scan.cpp) and cartesian, in plain loops.
#include "persontrack/ouster/xyz_lut.h"

#include <cmath>

#include "persontrack/numeric.h"

namespace persontrack::ouster {

namespace {
constexpr double kRangeUnit = 0.001;  // metres per range count (mm)
}  // namespace

double beam_offset_mm(const SensorInfo& info) {
    const Mat4& b = info.beam_to_lidar_transform;
    const double bx = b(0, 3), bz = b(2, 3);
    // The SDK uses the x/z norm of the beam offset only when there is a z component.
    return bz != 0.0 ? std::sqrt(bx * bx + bz * bz) : bx;
}

XYZLut make_xyz_lut(const SensorInfo& info) {
    XYZLut lut;
    lut.w = info.columns_per_frame;
    lut.h = info.pixels_per_column;
    const int w = lut.w, h = lut.h;
    if (w <= 0 || h <= 0 || int(info.beam_azimuth_angles.size()) < h ||
        int(info.beam_altitude_angles.size()) < h)
        return lut;
    lut.direction.assign(size_t(w) * h * 3, 0.0);
    lut.offset.assign(size_t(w) * h * 3, 0.0);

    const Mat4& b = info.beam_to_lidar_transform;
    const double bx = b(0, 3), bz = b(2, 3);
    const double beam_dist_mm = beam_offset_mm(info);
    const Mat4& t = info.lidar_to_sensor_transform;
    const double azimuth_radians = 2.0 * kPi<double> / w;

    for (int u = 0; u < h; ++u) {
        const double azimuth = -info.beam_azimuth_angles[u] * kPi<double> / 180.0;
        const double altitude = info.beam_altitude_angles[u] * kPi<double> / 180.0;
        const double cos_alt = std::cos(altitude), sin_alt = std::sin(altitude);
        for (int v = 0; v < w; ++v) {
            const double encoder = 2.0 * kPi<double> - v * azimuth_radians;
            const double d[3] = {std::cos(encoder + azimuth) * cos_alt,
                                 std::sin(encoder + azimuth) * cos_alt, sin_alt};
            const double o[3] = {std::cos(encoder) * bx - d[0] * beam_dist_mm,
                                 std::sin(encoder) * bx - d[1] * beam_dist_mm,
                                 -d[2] * beam_dist_mm + bz};
            const size_t i = (size_t(u) * w + v) * 3;
            for (int r = 0; r < 3; ++r) {
                lut.direction[i + r] =
                    (t(r, 0) * d[0] + t(r, 1) * d[1] + t(r, 2) * d[2]) * kRangeUnit;
                lut.offset[i + r] =
                    (t(r, 0) * o[0] + t(r, 1) * o[1] + t(r, 2) * o[2] + t(r, 3)) * kRangeUnit;
            }
        }
    }
    lut.direction_f.assign(lut.direction.begin(), lut.direction.end());
    lut.offset_f.assign(lut.offset.begin(), lut.offset.end());
    return lut;
}

namespace {

template <typename T>
void cartesian_impl(const LidarScan& scan, const XYZLut& lut, const std::vector<T>& dir,
                    const std::vector<T>& off, std::vector<T>& xyz) {
    const size_t n = size_t(lut.w) * lut.h;
    xyz.resize(n * 3);
    if (scan.range.size() != n || dir.size() != n * 3 || off.size() != n * 3) {
        std::fill(xyz.begin(), xyz.end(), T(0));
        return;
    }
    const uint32_t* range = scan.range.data();
    const T* d = dir.data();
    const T* o = off.data();
    T* out = xyz.data();
    // Branch-free so the compiler vectorizes; a zero range masks the offset to the origin.
    for (size_t i = 0; i < n; ++i) {
        const T r = T(range[i]);
        const T m = range[i] != 0 ? T(1) : T(0);
        out[3 * i + 0] = (r * d[3 * i + 0] + o[3 * i + 0]) * m;
        out[3 * i + 1] = (r * d[3 * i + 1] + o[3 * i + 1]) * m;
        out[3 * i + 2] = (r * d[3 * i + 2] + o[3 * i + 2]) * m;
    }
}

}  // namespace

void cartesian(const LidarScan& scan, const XYZLut& lut, std::vector<double>& xyz) {
    cartesian_impl(scan, lut, lut.direction, lut.offset, xyz);
}

void cartesian(const LidarScan& scan, const XYZLut& lut, std::vector<float>& xyz) {
    cartesian_impl(scan, lut, lut.direction_f, lut.offset_f, xyz);
}

}  // namespace persontrack::ouster
