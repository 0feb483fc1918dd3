// `persontrack bench`: per-stage timings of the pipeline over a capture or a simulated scenario,
// optionally against the PCL baseline on the same full scans.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "capture_input.h"
#include "commands.h"
#include "input_error.h"
#include "number_checks.h"
#include "persontrack/exit_codes.h"
#include "persontrack/io/pcap_reader.h"
#include "persontrack/io/pcap_scans.h"
#include "persontrack/ouster/metadata.h"
#include "persontrack/ouster/scan_batcher.h"
#include "persontrack/perception/pcl_baseline.h"
#include "persontrack/perception/pipeline.h"
#include "persontrack/perception/point_lut.h"
#include "persontrack/sim/scenario.h"
#include "persontrack/sim/simulator.h"

namespace persontrack::cli {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// This thread's CPU time (ms): on a shared machine the wall time includes waiting for a core.
double thread_cpu_ms() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

struct BenchCliOptions {
    std::string input, meta, preset = "default";
    bool baseline = false, json = false;
    int frames = -1;
};

struct Series {
    std::vector<double> v;
    double median() const { return quantile(0.5); }
    double p99() const { return quantile(0.99); }
    double quantile(double q) const {
        if (v.empty()) return 0;
        std::vector<double> s = v;
        std::sort(s.begin(), s.end());
        const size_t i = size_t(std::max(0.0, std::ceil(q * double(s.size())) - 1));
        return s[std::min(i, s.size() - 1)];
    }
};

// Feeds decoded scans to `each` with the decode time of each; returns false on bad input.
using ScanSink = std::function<bool(const perception::ScanPoints&, double decode_ms)>;

int feed_scenario(const BenchCliOptions& c, float& period, const ScanSink& each) {
    sim::Simulator simulator(sim::load_scenario(c.input), 1);
    const ouster::SensorInfo& info = simulator.info();
    period = float(simulator.frame_period_s());
    const perception::PointLut lut = perception::make_point_lut(info);
    const int n =
        c.frames >= 0 ? std::min(c.frames, simulator.frame_count()) : simulator.frame_count();
    sim::SimFrame f;
    perception::ScanPoints points;
    ouster::LidarScan scan;
    // One batcher for the run, as the daemon has: its buffers are made once, not per scan.
    ouster::ScanBatcher batcher(info);
    for (int i = 0; i < n; ++i) {
        simulator.frame(i, f);
        const auto dgrams = simulator.datagrams(f);
        // Decode as the daemon does: lidar packets -> scan batcher -> destaggered points.
        const auto t0 = Clock::now();
        bool got = false;
        for (const auto& d : dgrams)
            if (d.dst_port == info.udp_port_lidar)
                got = batcher.add(d.payload.data(), d.payload.size(), scan) || got;
        if (!got) got = batcher.flush(scan);
        if (!got) continue;
        perception::make_scan_points(scan, lut, points);
        if (!each(points, ms_since(t0))) break;
    }
    return kExitOk;
}

int feed_pcap(const BenchCliOptions& c, float& period, const ScanSink& each) {
    const CaptureInput in = open_capture(c.input, c.meta);
    const ouster::SensorInfo& info = in.info;
    period = 1.f / float(std::max(info.frames_per_second, 1));
    const perception::PointLut lut = perception::make_point_lut(info);
    // Packets are read into memory first so the decode time excludes file reading.
    std::vector<std::vector<uint8_t>> packets;
    io::PcapReader reader(c.input);
    io::UdpDatagram d;
    while (reader.next(d))
        if (d.dst_port == info.udp_port_lidar) packets.push_back(std::move(d.payload));
    ouster::ScanBatcher batcher(info);
    ouster::LidarScan scan;
    perception::ScanPoints points;
    int emitted = 0;
    auto t0 = Clock::now();
    auto emit = [&]() {
        perception::make_scan_points(scan, lut, points);
        ++emitted;
        const bool more = each(points, ms_since(t0));
        t0 = Clock::now();
        return more && (c.frames < 0 || emitted < c.frames);
    };
    bool more = true;
    for (size_t i = 0; more && i < packets.size(); ++i)
        if (batcher.add(packets[i].data(), packets[i].size(), scan)) more = emit();
    if (more && batcher.flush(scan)) emit();
    io::CaptureStats st;  // judged as every tool judges its decoding
    st.pcap = reader.counters();
    st.batcher = batcher.counters();
    st.lidar_datagrams = packets.size();
    st.scans = uint64_t(emitted);
    judge_decoding("bench", in, st);
    return kExitOk;
}

double outside_stages(const perception::StageTimings& t) {
    return t.total - (t.view_motion + t.voxelize + t.background + t.segmentation +
                      t.classification + t.tracking + t.upkeep);
}

// Every stage's timings over the run; steady state only (model ready, no calibration work).
struct BenchStats {
    Series decode, view_motion, voxelize, background, segmentation, classification, tracking,
        upkeep, total, base;
    Series other;  // the pipeline's time outside every stage timer
    double creation_ms = 0, calibration_ms = 0, wall_ms = 0;
    // The whole first scan through the pipeline (view reference, floor tilt search, geometry,
    // creation), wall and this thread's CPU time.
    double first_scan_ms = 0, first_scan_cpu_ms = 0;
    perception::StageTimings creation;  // the first scan's stages, which creation_ms includes
    int frames = 0, w = 0, h = 0;

    void add(const perception::FrameResult& r, double decode_ms) {
        ++frames;
        wall_ms += decode_ms + r.timings.total;
        if (frames == 1) {
            creation_ms = r.timings.background_build;
            creation = r.timings;
        } else if (r.timings.background_build > 0)
            calibration_ms += r.timings.background_build;
        else if (r.background_ready) {
            decode.v.push_back(decode_ms);
            voxelize.v.push_back(r.timings.voxelize);
            background.v.push_back(r.timings.background);
            segmentation.v.push_back(r.timings.segmentation);
            classification.v.push_back(r.timings.classification);
            tracking.v.push_back(r.timings.tracking);
            view_motion.v.push_back(r.timings.view_motion);
            upkeep.v.push_back(r.timings.upkeep);
            total.v.push_back(r.timings.total);
            other.v.push_back(outside_stages(r.timings));
        }
    }
    double fps() const { return wall_ms > 0 ? 1000.0 * frames / wall_ms : 0; }
    double ratio() const { return total.median() > 0 ? base.median() / total.median() : 0; }
};

// The input's scans through the pipeline (and the PCL baseline with --baseline).
BenchStats measure(const BenchCliOptions& c, perception::PipelineParams params, bool scenario) {
    BenchStats b;
    std::unique_ptr<perception::Pipeline> pipe;
    float period = 0.1f;
    // The frame period must be known before the first scan; both feeders set it first.
    auto each = [&](const perception::ScanPoints& s, double decode_ms) {
        if (!pipe) {
            params.frame_period_s = period;
            pipe = std::make_unique<perception::Pipeline>(params);
        }
        b.w = s.w;
        b.h = s.h;
        const bool first = b.frames == 0;
        const double cpu0 = thread_cpu_ms();
        const auto t0 = Clock::now();
        b.add(pipe->process(s), decode_ms);
        if (first) {
            b.first_scan_ms = ms_since(t0);
            b.first_scan_cpu_ms = thread_cpu_ms() - cpu0;
        }
        if (c.baseline) {
            const auto t0 = Clock::now();
            perception::run_pcl_baseline(s);
            b.base.v.push_back(ms_since(t0));
        }
        return true;
    };
    if (scenario)
        feed_scenario(c, period, each);
    else
        feed_pcap(c, period, each);
    return b;
}

struct Row {
    const char* name;
    const Series* s;
};

std::vector<Row> stage_rows(const BenchStats& b) {
    return {{"decode", &b.decode},
            {"view_motion", &b.view_motion},
            {"voxelize", &b.voxelize},
            {"background", &b.background},
            {"segmentation", &b.segmentation},
            {"classification", &b.classification},
            {"tracking", &b.tracking},
            {"upkeep", &b.upkeep},
            {"other", &b.other}};
}

// The part of the first scan's creation spent building the model from the classified voxels.
double creation_model_ms(const BenchStats& b) {
    return b.creation_ms - b.creation.voxelize - b.creation.segmentation -
           b.creation.classification;
}

void print_json(const BenchCliOptions& c, const BenchStats& b) {
    nlohmann::json j;
    j["input"] = c.input;
    j["preset"] = c.preset;
    j["frames"] = b.frames;
    j["steady_frames"] = b.total.v.size();
    j["width"] = b.w;
    j["height"] = b.h;
    j["median_ms"] = b.total.median();
    j["p99_ms"] = b.total.p99();
    j["background_ms"] = b.creation_ms;
    j["background_cpu_ms"] = b.creation.background_build_cpu;
    j["first_scan_ms"] = b.first_scan_ms;
    j["first_scan_cpu_ms"] = b.first_scan_cpu_ms;
    j["creation_stages_ms"] = {{"voxelize", b.creation.voxelize},
                               {"segmentation", b.creation.segmentation},
                               {"classification", b.creation.classification},
                               {"model", creation_model_ms(b)}};
    j["calibration_ms"] = b.calibration_ms;
    j["fps"] = b.fps();
    for (const auto& r : stage_rows(b))
        j["stages"][r.name] = {{"median_ms", r.s->median()}, {"p99_ms", r.s->p99()}};
    if (c.baseline) {
        j["baseline_median_ms"] = b.base.median();
        j["baseline_p99_ms"] = b.base.p99();
        j["ratio"] = b.ratio();
    }
    std::cout << j.dump() << "\n";
}

void print_table(const BenchCliOptions& c, const BenchStats& b) {
    std::printf("bench %s: %d frames (%zu steady), %dx%d, preset %s\n", c.input.c_str(), b.frames,
                b.total.v.size(), b.h, b.w, c.preset.c_str());
    std::printf("  %-16s %10s %10s\n", "stage", "median_ms", "p99_ms");
    for (const auto& r : stage_rows(b))
        std::printf("  %-16s %10.3f %10.3f\n", r.name, r.s->median(), r.s->p99());
    std::printf("  %-16s %10.3f %10.3f\n", "pipeline", b.total.median(), b.total.p99());
    std::printf("  background creation %.2f ms (first scan; %.2f ms CPU), calibration %.2f ms\n",
                b.creation_ms, b.creation.background_build_cpu, b.calibration_ms);
    std::printf(
        "    of which voxelize %.2f, segmentation %.2f, classification %.2f, model %.2f ms\n",
        b.creation.voxelize, b.creation.segmentation, b.creation.classification,
        creation_model_ms(b));
    std::printf("  first scan %.2f ms wall, %.2f ms CPU (creation, floor tilt search, geometry)\n",
                b.first_scan_ms, b.first_scan_cpu_ms);
    std::printf("  %.1f frames/s over the whole input (decode + pipeline)\n", b.fps());
    if (c.baseline)
        std::printf(
            "  PCL baseline (VoxelGrid 0.1 m + EuclideanClusterExtraction 0.2 m): median "
            "%.2f ms, p99 %.2f ms; ratio baseline/ours %.1fx\n",
            b.base.median(), b.base.p99(), b.ratio());
}

int run_bench(const BenchCliOptions& c) {
    perception::PipelineParams params;
    try {
        params = perception::preset_params(c.preset);
    } catch (const std::exception& e) {
        return report("bench", CliError(Problem::BadArgument, "--preset", e.what()));
    }
    const std::string ext = std::filesystem::path(c.input).extension().string();
    const bool scenario = ext == ".yaml" || ext == ".yml";
    BenchStats b;
    try {
        if (!std::filesystem::exists(c.input)) throw CliError(Problem::MissingInput, c.input);
        b = measure(c, params, scenario);
        if (b.frames == 0) throw CliError(Problem::NoScan, c.input);
    } catch (const std::exception&) {
        return report_current("bench", std::current_exception(), c.input);
    }
    if (c.json)
        print_json(c, b);
    else
        print_table(c, b);
    return kExitOk;
}

}  // namespace

void add_bench(CLI::App& app, int& exit_code) {
    auto c = std::make_shared<BenchCliOptions>();
    auto* cmd = app.add_subcommand("bench", "Per-stage pipeline timings on a capture or scenario");
    cmd->add_option("input", c->input, "Capture (.pcap) or scenario (.yaml)")->required();
    cmd->add_option("--meta", c->meta, "Sensor metadata JSON (default: X.json beside X.pcap)");
    cmd->add_option("--preset", c->preset, "Pipeline preset: default or paper")
        ->default_str("default");
    cmd->add_option("--frames", c->frames, "Only the first N frames")->check(kNonNegative);
    cmd->add_flag("--baseline", c->baseline, "Also time the PCL baseline on the same full scans");
    cmd->add_flag("--json", c->json, "Print one JSON object instead of the table");
    cmd->callback([c, &exit_code]() { exit_code = run_bench(*c); });
}

}  // namespace persontrack::cli
