// Pipeline stage micro-benchmarks on simulated 32x1024 scans: background creation (first scan),
// steady state with 2 persons and with the 8-person crowd (`persontrack bench --baseline` times
// PCL).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "persontrack/perception/point_lut.h"
#include "persontrack/perception/pipeline.h"
#include "persontrack/sim/simulator.h"

using namespace persontrack;

namespace {

// The first n frames of a scenario as pipeline input.
std::vector<perception::ScanPoints> scans_of(const std::string& scenario, int first, int n,
                                             float& period) {
    sim::Simulator s(
        sim::load_scenario(std::string(PT_SOURCE_DIR) + "/tools/scenarios/" + scenario + ".yaml"),
        1);
    period = float(s.frame_period_s());
    const auto lut = perception::make_point_lut(s.info());
    std::vector<perception::ScanPoints> out(static_cast<size_t>(n));
    sim::SimFrame f;
    for (int i = 0; i < n; ++i) {
        s.frame(first + i, f);
        perception::make_scan_points(f.scan, lut, out[size_t(i)]);
    }
    return out;
}

void BM_BackgroundCreation(benchmark::State& state) {
    float period = 0.1f;
    const auto scans = scans_of("baseline", 0, 1, period);
    auto p = perception::preset_params("default");
    p.frame_period_s = period;
    for (auto _ : state) {
        perception::Pipeline pipe(p);
        benchmark::DoNotOptimize(pipe.process(scans[0]));
    }
}
BENCHMARK(BM_BackgroundCreation)->Unit(benchmark::kMillisecond);

// Steady state: the model is built from the first frames, then frames cycle.
void steady(benchmark::State& state, const char* scenario) {
    float period = 0.1f;
    const auto warm = scans_of(scenario, 0, 5, period);
    const auto scans = scans_of(scenario, 60, 40, period);
    auto p = perception::preset_params("default");
    p.frame_period_s = period;
    perception::Pipeline pipe(p);
    for (const auto& s : warm) pipe.process(s);
    size_t i = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(pipe.process(scans[i]));
        i = (i + 1) % scans.size();
    }
}
void BM_SteadyTwoPersons(benchmark::State& state) { steady(state, "two-persons"); }
void BM_SteadyCrowd(benchmark::State& state) { steady(state, "crowd"); }
BENCHMARK(BM_SteadyTwoPersons)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SteadyCrowd)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
