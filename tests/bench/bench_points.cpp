// Points from a decoded scan (make_scan_points) at 32x1024 and 128x2048, against the previous
// implementation (per pixel: modulo destagger, direction normalised with a square root, branches
// on missing fields) kept here as the baseline run in the same process. Medians of CPU time.
//
//   build/bench_points --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "persontrack/ouster/metadata.h"
#include "persontrack/ouster/xyz_lut.h"
#include "persontrack/perception/point_lut.h"
#include "persontrack/perception/scan_points.h"

using namespace persontrack;

namespace {

// The implementation before the point LUT (git 3779cf8), verbatim but for names.
void previous_make_scan_points(const ouster::LidarScan& scan, const ouster::XYZLut& lut,
                               const std::vector<int>& shifts, perception::ScanPoints& out) {
    const int w = scan.w, h = scan.h;
    if (out.w != w || out.h != h || out.x.size() != size_t(w) * h) out.resize(w, h);
    for (int r = 0; r < h; ++r) {
        const int shift = int(shifts.size()) > r ? shifts[r] : 0;
        const int s = ((shift % w) + w) % w;
        for (int c = 0; c < w; ++c) {
            const size_t src = size_t(r) * w + c, dst = size_t(r) * w + (c + s) % w;
            const uint32_t mm = scan.range.empty() ? 0 : scan.range[src];
            out.signal[dst] = scan.signal.empty() ? 0 : scan.signal[src];
            out.reflectivity[dst] = scan.reflectivity.empty() ? 0 : scan.reflectivity[src];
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

// An OS-0 (32 or 128 beams, real metadata) in the given column count; random ranges up to 30 m
// with a fifth missing, as an indoor scan.
struct Setup {
    ouster::SensorInfo info;
    ouster::LidarScan scan;
    Setup(const char* base, int w) {
        info =
            ouster::load_metadata(std::string(PT_SHARED_DIR) + "/ouster-samples/" + base + ".json");
        info.columns_per_frame = w;
        scan = ouster::LidarScan(w, info.pixels_per_column, false);
        std::mt19937 rng(1);
        for (size_t i = 0; i < scan.range.size(); ++i) {
            scan.range[i] = rng() % 5 == 0 ? 0 : rng() % 30000;
            scan.signal[i] = uint16_t(rng());
            scan.reflectivity[i] = uint8_t(rng());
        }
    }
};

void points_now(benchmark::State& state, const char* base, int w) {
    const Setup s(base, w);
    const perception::PointLut lut = perception::make_point_lut(s.info);
    perception::ScanPoints out;
    for (auto _ : state) {
        perception::make_scan_points(s.scan, lut, out);
        benchmark::DoNotOptimize(out.range_m.data());
    }
}

void points_before(benchmark::State& state, const char* base, int w) {
    const Setup s(base, w);
    const ouster::XYZLut lut = ouster::make_xyz_lut(s.info);
    perception::ScanPoints out;
    for (auto _ : state) {
        previous_make_scan_points(s.scan, lut, s.info.pixel_shift_by_row, out);
        benchmark::DoNotOptimize(out.range_m.data());
    }
}

}  // namespace

BENCHMARK_CAPTURE(points_before, 32x1024, "OS-0-32-U1_v2.2.0_1024x10", 1024)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(points_now, 32x1024, "OS-0-32-U1_v2.2.0_1024x10", 1024)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(points_before, 128x2048, "OS-0-128-U1_v2.3.0_1024x10", 2048)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(points_now, 128x2048, "OS-0-128-U1_v2.3.0_1024x10", 2048)
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
