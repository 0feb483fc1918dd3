// `persontrack sim`: a scenario file ray-cast into a pcap, truth JSONL and metadata JSON.
#include <chrono>
#include <iostream>
#include <memory>

#include "commands.h"
#include "input_error.h"
#include "persontrack/exit_codes.h"
#include "persontrack/io/pcap_reader.h"
#include "persontrack/sim/simulator.h"

namespace persontrack::cli {
namespace {

struct SimOptions {
    std::string scenario, out, truth, meta;
    int frames = -1;
    uint64_t seed = 1;
    bool quiet = false;
};

int run_sim(const SimOptions& o) {
    sim::Scenario sc;
    try {
        require_file(o.scenario);
        sc = sim::load_scenario(o.scenario);
    } catch (const std::exception&) {
        return report_current("sim", std::current_exception(), o.scenario);
    }
    try {
        sim::Simulator simulator(std::move(sc), o.seed);
        const auto t0 = std::chrono::steady_clock::now();
        const auto r = sim::write_simulation(simulator, o.out, o.truth, o.meta, o.frames);
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (!o.quiet)
            std::cerr << "persontrack sim: " << o.out << ": " << r.frames << " frames ("
                      << simulator.info().lidar_mode << ", "
                      << ouster::to_string(simulator.info().udp_profile_lidar) << "), "
                      << r.lidar_packets << " lidar + " << r.imu_packets << " IMU packets, "
                      << int(r.frames / std::max(s, 1e-9)) << " frames/s\n";
        return kExitOk;
    } catch (const sim::ScenarioError& e) {
        return report("sim", CliError(Problem::BadInput, o.scenario, e.what()));
    } catch (const std::runtime_error& e) {  // an output that cannot be written
        return report("sim", CliError(Problem::CannotCreate, "", e.what()));
    }
}

}  // namespace

void add_sim(CLI::App& app, int& exit_code) {
    auto o = std::make_shared<SimOptions>();
    auto* cmd = app.add_subcommand(
        "sim", "Simulate a scenario (tools/scenarios/*.yaml) into Ouster packets and truth");
    cmd->add_option("scenario", o->scenario, "Scenario YAML file")->required();
    cmd->add_option("--out", o->out, "Output capture (pcap)")->required();
    cmd->add_option("--truth", o->truth, "Per-frame truth, JSON lines");
    cmd->add_option("--meta-out", o->meta, "Sensor metadata JSON of the simulated sensor");
    cmd->add_option("--frames", o->frames, "Simulate only the first N frames")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--seed", o->seed, "Noise seed; same file + seed = same bytes")->default_val(1);
    cmd->add_flag("-q,--quiet", o->quiet, "No summary line on stderr");
    cmd->callback([o, &exit_code] { exit_code = run_sim(*o); });
}

}  // namespace persontrack::cli
