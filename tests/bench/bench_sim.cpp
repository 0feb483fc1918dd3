// Simulator speed: frames per second for the office scenarios (issue 3 asks >= 50 frames/s for a
// 32x1024 office scene on one core), ray casting alone and with packet encoding.
#include <benchmark/benchmark.h>

#include <string>

#include "persontrack/sim/packet_encoder.h"
#include "persontrack/sim/simulator.h"

using namespace persontrack;

namespace {

sim::Scenario load(const std::string& name) {
    return sim::load_scenario(std::string(PT_SOURCE_DIR) + "/tools/scenarios/" + name + ".yaml");
}

void frames(benchmark::State& state, const std::string& name, bool packets) {
    sim::Simulator s(load(name), 1);
    sim::SimFrame f;
    int i = 0;
    size_t n = 0;
    for (auto _ : state) {
        s.frame(i, f);
        if (packets) n += s.datagrams(f).size();
        i = (i + 1) % s.frame_count();
    }
    benchmark::DoNotOptimize(n);
    state.counters["frames/s"] =
        benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["rays"] = double(s.info().columns_per_frame * s.info().pixels_per_column);
}

void BM_SimFrame_Baseline(benchmark::State& st) { frames(st, "baseline", false); }
void BM_SimFramePackets_Baseline(benchmark::State& st) { frames(st, "baseline", true); }
void BM_SimFramePackets_Crowd(benchmark::State& st) { frames(st, "crowd", true); }
void BM_SimFramePackets_Baseline2048(benchmark::State& st) { frames(st, "baseline-2048x10", true); }

void BM_EncodePackets(benchmark::State& state) {
    sim::Simulator s(load("baseline"), 1);
    sim::SimFrame f;
    s.frame(10, f);
    for (auto _ : state) {
        auto p = sim::encode_lidar_packets(s.format(), f.scan);
        benchmark::DoNotOptimize(p.data());
    }
    state.counters["frames/s"] =
        benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_SimFrame_Baseline)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimFramePackets_Baseline)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimFramePackets_Crowd)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimFramePackets_Baseline2048)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EncodePackets)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
