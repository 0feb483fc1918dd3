// Background model creation (the first scan, thesis 4.2.1) at 32x1024 and 128x2048: the whole
// first scan through the pipeline, and the model's per-pixel cover of every voxel of that scan
// with the kernel now (background_cover.h) against the previous one (tests/support) in the same
// process; the floor-tilt search now against the previous one. CPU time, so that other jobs on
// the machine matter less.
//
//   build/bench_background --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "../support/previous_background_cover.h"
#include "../support/previous_floor_up.h"
#include "../support/two_persons_on.h"
#include "persontrack/perception/background_cover.h"
#include "persontrack/perception/level_frame.h"
#include "persontrack/perception/params.h"
#include "persontrack/perception/pipeline.h"
#include "persontrack/perception/point_lut.h"
#include "persontrack/perception/scan_geometry.h"
#include "persontrack/perception/supervoxel.h"
#include "persontrack/sim/simulator.h"

using namespace persontrack;
using namespace persontrack::perception;

namespace {

// The two-persons office's first frame seen by a built-in sensor (32 or 128 beams) in `mode`.
struct Scene {
    ScanPoints scan;
    ScanGeometry geom;
    VoxelSet voxels;
    PipelineParams params = preset_params("default");

    Scene(const char* model, const char* mode) {
        sim::Simulator s(pt_test::two_persons_on(PT_SOURCE_DIR, model, mode), 1);
        params.frame_period_s = float(s.frame_period_s());
        sim::SimFrame f;
        s.frame(0, f);
        make_scan_points(f.scan, make_point_lut(s.info()), scan);
        geom = make_scan_geometry(scan);
        VoxelScratch scratch;
        voxelize(scan, geom, params.voxel, nullptr, scratch, voxels);
        mark_ground(voxels, estimate_floor_z(voxels, params.voxel), params.voxel);
    }
    float rho() const { return params.background.radius_factor * params.voxel.radius; }
};

const Scene& scene(int beams) {
    static const Scene s32("OS-0-32", "1024x10"), s128("OS-0-128", "2048x10");
    return beams == 32 ? s32 : s128;
}

void BM_FirstScan(benchmark::State& state) {
    const Scene& s = scene(int(state.range(0)));
    for (auto _ : state) {
        Pipeline pipe(s.params);
        benchmark::DoNotOptimize(pipe.process(s.scan));
    }
}

void BM_CoverNow(benchmark::State& state) {
    const Scene& s = scene(int(state.range(0)));
    const PixelRays rays{s.scan.dir_x.data(), s.scan.dir_y.data(), s.scan.dir_z.data()};
    std::vector<RangeSlot> slots(s.scan.dir_x.size());
    for (auto _ : state) {
        std::fill(slots.begin(), slots.end(), RangeSlot{});
        for (const SuperVoxel& v : s.voxels.voxels)
            cover_voxel(s.geom, rays, CoverVoxel{v.centre, v.seed, 0.f}, s.rho(), nullptr,
                        slots.data());
        benchmark::DoNotOptimize(slots.data());
    }
    state.counters["voxels"] = double(s.voxels.voxels.size());
}

void BM_CoverPrevious(benchmark::State& state) {
    const Scene& s = scene(int(state.range(0)));
    std::vector<RangeSlot> slots(s.scan.dir_x.size());
    for (auto _ : state) {
        std::fill(slots.begin(), slots.end(), RangeSlot{});
        for (const SuperVoxel& v : s.voxels.voxels)
            pt_previous::cover(s.geom, s.scan, v, s.rho(), s.params.background.floor_cover_m,
                               nullptr, slots);
        benchmark::DoNotOptimize(slots.data());
    }
}

// The floor-tilt search of the first scan (level_frame.h), now and before.
void BM_FloorNow(benchmark::State& state) {
    const Scene& s = scene(int(state.range(0)));
    Eigen::Vector3f up;
    for (auto _ : state) benchmark::DoNotOptimize(floor_up(s.voxels, up));
}

void BM_FloorPrevious(benchmark::State& state) {
    const Scene& s = scene(int(state.range(0)));
    Eigen::Vector3f up;
    for (auto _ : state) benchmark::DoNotOptimize(pt_previous::floor::floor_up(s.voxels, up));
}

BENCHMARK(BM_FloorPrevious)->Arg(32)->Arg(128)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FloorNow)->Arg(32)->Arg(128)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CoverPrevious)->Arg(32)->Arg(128)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CoverNow)->Arg(32)->Arg(128)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FirstScan)->Arg(32)->Arg(128)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
