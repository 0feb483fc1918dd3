// `persontrack scan-stats`: the realism statistics of issue 16 for a capture (or a simulated
// scenario), so a user can check the simulator against their own sensor.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "capture_input.h"
#include "commands.h"
#include "input_error.h"
#include "number_checks.h"
#include "persontrack/eval/scan_stats.h"
#include "persontrack/exit_codes.h"
#include "persontrack/io/pcap_scans.h"
#include "persontrack/sim/simulator.h"

namespace persontrack::cli {
namespace {

enum class StatsFormat { Table, Json };

struct ScanStatsOptions {
    std::string input, meta;
    int frames = 0;  // 0: all
    int lidar_port = -1;
    uint64_t seed = 1;
    StatsFormat format = StatsFormat::Table;
};

bool is_scenario(const std::string& path) {
    const auto ends = [&](const char* s) {
        const std::string e(s);
        return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
    };
    return ends(".yaml") || ends(".yml");
}

eval::ScanStats capture_stats(const ScanStatsOptions& o, std::string& sensor) {
    const CaptureInput in = open_capture(o.input, o.meta, o.lidar_port);
    const ouster::XYZLut lut = ouster::make_xyz_lut(in.info);
    eval::ScanStatsAccumulator acc;
    io::CaptureCallbacks cb;
    cb.on_scan = [&](const ouster::LidarScan& s) {
        eval::accumulate(eval::make_scan_images(s, in.info, lut), acc);
        return o.frames == 0 || int(acc.scans) < o.frames;
    };
    const io::CaptureStats st = io::decode_capture(in.pcap, in.info, cb, in.lidar_port);
    judge_decoding("scan-stats", in, st);
    sensor = in.info.prod_line + " " + in.info.fw_rev + " " + in.info.lidar_mode;
    return eval::finish(acc);
}

eval::ScanStats scenario_stats(const ScanStatsOptions& o, std::string& sensor) {
    require_file(o.input);
    sim::Simulator simulator(sim::load_scenario(o.input), o.seed);
    const ouster::XYZLut lut = ouster::make_xyz_lut(simulator.info());
    eval::ScanStatsAccumulator acc;
    sim::SimFrame f;
    const int n =
        o.frames == 0 ? simulator.frame_count() : std::min(o.frames, simulator.frame_count());
    for (int i = 0; i < n; ++i) {
        simulator.frame(i, f);
        eval::accumulate(eval::make_scan_images(f.scan, simulator.info(), lut), acc);
    }
    if (acc.scans == 0) throw CliError(Problem::NoScan, o.input, "the scenario has no frame");
    sensor = "simulated " + simulator.info().prod_line + " " + simulator.info().lidar_mode;
    return eval::finish(acc);
}

void print_table(const std::string& input, const std::string& sensor, const eval::ScanStats& s) {
    std::printf("%s: %s, %llu scans, %llu measured pixels\n", input.c_str(), sensor.c_str(),
                static_cast<unsigned long long>(s.scans),
                static_cast<unsigned long long>(s.pixels));
    for (const auto& row : eval::stat_rows(s)) {
        if (std::isnan(row.value))
            std::printf("  %-66s %10s\n", row.label.c_str(), "-");
        else
            std::printf("  %-66s %10.3g\n", row.label.c_str(), row.value);
    }
}

void print_json(const std::string& input, const std::string& sensor, const eval::ScanStats& s) {
    nlohmann::ordered_json j;
    j["input"] = input;
    j["sensor"] = sensor;
    j["scans"] = s.scans;
    j["pixels"] = s.pixels;
    nlohmann::ordered_json stats = nlohmann::ordered_json::object();
    for (const auto& row : eval::stat_rows(s))
        stats[row.key] =
            std::isnan(row.value) ? nlohmann::ordered_json() : nlohmann::ordered_json(row.value);
    j["stats"] = stats;
    std::cout << j.dump(2) << "\n";
}

int run_scan_stats(const ScanStatsOptions& o) {
    try {
        std::string sensor;
        const eval::ScanStats s =
            is_scenario(o.input) ? scenario_stats(o, sensor) : capture_stats(o, sensor);
        if (o.format == StatsFormat::Json)
            print_json(o.input, sensor, s);
        else
            print_table(o.input, sensor, s);
        return kExitOk;
    } catch (const std::exception&) {
        return report_current("scan-stats", std::current_exception(), o.input);
    }
}

}  // namespace

void add_scan_stats(CLI::App& app, int& exit_code) {
    auto o = std::make_shared<ScanStatsOptions>();
    CLI::App* sub = app.add_subcommand(
        "scan-stats",
        "Measure how a sensor's scans look (clustered dropouts, mixed pixels at depth steps, "
        "noise by range and signal, intensity levels): compare your sensor with the simulator");
    sub->add_option("input", o->input,
                    "Capture (.pcap), or a scenario (.yaml) to measure the simulator on it")
        ->required();
    sub->add_option("--meta", o->meta, "Sensor metadata JSON (default: the .json beside the pcap)");
    sub->add_option("--frames", o->frames, "Measure only the first N scans (default: all)")
        ->check(kPositive);
    sub->add_option("--format", o->format, "table or json")
        ->transform(CLI::CheckedTransformer(
            std::map<std::string, StatsFormat>{{"table", StatsFormat::Table},
                                               {"json", StatsFormat::Json}},
            CLI::ignore_case))
        ->default_str("table");
    sub->add_option("--lidar-port", o->lidar_port, "Lidar UDP port (default: from the metadata)")
        ->check(CLI::Range(1, 65535));
    sub->add_option("--seed", o->seed, "Noise seed of a simulated scenario")->default_val(1);
    sub->callback([o, &exit_code] { exit_code = run_scan_stats(*o); });
}

}  // namespace persontrack::cli
