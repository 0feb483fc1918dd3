// View motion's per-pixel comparison (view_compare.h) at 32x1024 and 128x2048: the kernel now
// against the previous loop (tests/support) in the same process, on consecutive frames of the
// two-persons office (persons walking: a few pixels change, most are steady). CPU time.
//
//   build/bench_view_motion --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "../support/previous_view_compare.h"
#include "../support/two_persons_on.h"
#include "persontrack/perception/point_lut.h"
#include "persontrack/perception/scan_points.h"
#include "persontrack/perception/view_compare.h"
#include "persontrack/sim/simulator.h"

using namespace persontrack;
using namespace persontrack::perception;

namespace {

// Ranges of frames 0 and 1 of the two-persons office seen by a built-in sensor in `mode`.
struct Frames {
    std::vector<float> first, second;

    Frames(const char* model, const char* mode) {
        sim::Simulator s(pt_test::two_persons_on(PT_SOURCE_DIR, model, mode), 1);
        const PointLut lut = make_point_lut(s.info());
        sim::SimFrame f;
        ScanPoints points;
        s.frame(0, f);
        make_scan_points(f.scan, lut, points);
        first = points.range_m;
        s.frame(1, f);
        make_scan_points(f.scan, lut, points);
        second = points.range_m;
    }
};

const Frames& frames(int beams) {
    static const Frames f32("OS-0-32", "1024x10"), f128("OS-0-128", "2048x10");
    return beams == 32 ? f32 : f128;
}

template <typename Kernel>
void run(benchmark::State& state, Kernel kernel) {
    const Frames& f = frames(int(state.range(0)));
    const size_t n = f.first.size();
    std::vector<float> ref = f.first, prev = f.first;
    std::vector<uint16_t> steady(n, 0);
    const ViewCompareParams p;
    bool odd = false;
    for (auto _ : state) {  // the two frames in turn, as scans come
        const std::vector<float>& range = odd ? f.first : f.second;
        odd = !odd;
        benchmark::DoNotOptimize(
            kernel(range.data(), ref.data(), prev.data(), steady.data(), n, p));
    }
}

void BM_ComparePrevious(benchmark::State& state) { run(state, pt_previous::compare_views); }
void BM_CompareNow(benchmark::State& state) { run(state, compare_views); }

BENCHMARK(BM_ComparePrevious)->Arg(32)->Arg(128)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CompareNow)->Arg(32)->Arg(128)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
