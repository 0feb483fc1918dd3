// `persontrack sim`: a scenario file ray-cast into a pcap, truth JSONL and metadata JSON.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>

#include "commands.h"
#include "input_error.h"
#include "number_checks.h"
#include "persontrack/exit_codes.h"
#include "persontrack/io/pcap_reader.h"
#include "persontrack/sim/random_scenario.h"
#include "persontrack/sim/simulator.h"

namespace persontrack::cli {
namespace {

struct SimOptions {
    std::string scenario, out, truth, meta;
    std::optional<uint64_t> random;  // --random SEED: a generated scenario instead of a file
    std::string write_scenario;      // where the generated scenario's YAML goes
    std::string metadata;            // with --random: this sensor instead of a drawn built-in
    std::optional<sim::SensorModel> model;       // with --random: sensor model (and its clothing)
    sim::Traffic traffic = sim::Traffic::Mixed;  // --traffic
    int frames = -1;
    uint64_t seed = 1;
    bool quiet = false;
};

// --random SEED: the generated scenario, written to --write-scenario and read back from that
// text, so what is simulated is exactly what the file says.
int random_scenario(const SimOptions& o, sim::Scenario& sc) {
    sim::RandomFacts facts;
    sim::RandomOptions options;
    options.model = o.model.value_or(sim::SensorModel::Ideal);
    options.traffic = o.traffic;
    sim::Scenario drawn = sim::random_scenario(*o.random, &facts, options);
    if (!o.metadata.empty()) {  // the user's own sensor; everything else as the seed draws it
        try {
            require_file(o.metadata);
        } catch (const std::exception&) {
            return report_current("sim", std::current_exception(), o.metadata);
        }
        drawn.sensor.metadata = std::filesystem::absolute(o.metadata).lexically_normal().string();
        facts.model = std::filesystem::path(o.metadata).filename().string();
    }
    const std::string yaml = sim::scenario_yaml(drawn, sim::random_header(facts, drawn));
    if (!o.write_scenario.empty()) {
        std::ofstream f(o.write_scenario, std::ios::binary | std::ios::trunc);
        if (!f) return report("sim", CliError(Problem::CannotCreate, o.write_scenario));
        f << yaml;
        if (!f.flush()) return report("sim", CliError(Problem::WriteFailed, o.write_scenario));
    }
    const std::string name = o.write_scenario.empty() ? drawn.name : o.write_scenario;
    try {
        sc = sim::parse_scenario(yaml, name, ".");
        sc.name = drawn.name;
    } catch (const sim::ScenarioError& e) {  // a generator bug: say so rather than simulate
        std::cerr << "persontrack sim: internal error: --random " << *o.random
                  << " made a scenario that does not parse: " << e.what() << "\n";
        return kExitSoftware;
    }
    return kExitOk;
}

// `sensors:`: one capture + metadata per sensor, named with its serial, and the site truth.
int run_site_sim(const SimOptions& o, const sim::Scenario& sc) {
    const auto r = sim::write_site_simulation(sc, o.seed, o.out, o.truth, o.meta, o.frames);
    if (o.quiet) return kExitOk;
    for (size_t i = 0; i < r.pcaps.size(); ++i)
        std::cerr << "persontrack sim: " << r.pcaps[i] << " + " << r.metas[i] << ": "
                  << r.per_sensor[i].frames << " frames, " << r.per_sensor[i].lidar_packets
                  << " lidar + " << r.per_sensor[i].imu_packets << " IMU packets\n";
    if (!o.truth.empty()) std::cerr << "persontrack sim: " << o.truth << ": site truth\n";
    return kExitOk;
}

int run_sim(const SimOptions& o) {
    sim::Scenario sc;
    if (o.random.has_value() == !o.scenario.empty())
        return report("sim",
                      CliError(Problem::BadArgument, "", "give a scenario file or --random SEED"));
    if (!o.metadata.empty() && !o.random)
        return report("sim", CliError(Problem::BadArgument, "",
                                      "--metadata goes with --random (a scenario file names its "
                                      "sensor in sensor.metadata)"));
    if (o.model && !o.random)
        return report("sim", CliError(Problem::BadArgument, "",
                                      "--model goes with --random (a scenario file names its "
                                      "model in sensor.model)"));
    if (o.traffic != sim::Traffic::Mixed && !o.random)
        return report("sim", CliError(Problem::BadArgument, "",
                                      "--traffic goes with --random (a scenario file lists its "
                                      "persons)"));
    if (o.out.empty() && (!o.random || o.write_scenario.empty()))
        return report("sim", CliError(Problem::BadArgument, "",
                                      "--out is required (with --random, --write-scenario alone "
                                      "only writes the scenario)"));
    if (o.random) {
        if (const int rc = random_scenario(o, sc); rc != kExitOk || o.out.empty()) return rc;
    } else {
        try {
            require_file(o.scenario);
            sc = sim::load_scenario(o.scenario);
        } catch (const std::exception&) {
            return report_current("sim", std::current_exception(), o.scenario);
        }
    }
    try {
        if (!sc.sensors.empty()) return run_site_sim(o, sc);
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
        return report("sim", CliError(Problem::BadInput, "", e.what()));  // what() names the file
    } catch (const std::runtime_error& e) {  // an output that cannot be written
        return report("sim", CliError(Problem::CannotCreate, "", e.what()));
    }
}

}  // namespace

void add_sim(CLI::App& app, int& exit_code) {
    auto o = std::make_shared<SimOptions>();
    auto* cmd = app.add_subcommand(
        "sim", "Simulate a scenario (tools/scenarios/*.yaml) into Ouster packets and truth");
    cmd->add_option("scenario", o->scenario, "Scenario YAML file (or --random SEED)");
    cmd->add_option("--random", o->random,
                    "Generate a random scenario from this seed instead (place, sensor, mount, "
                    "persons, movers; same seed = same scenario)")
        ->check(kNonNegative);
    cmd->add_option("--write-scenario", o->write_scenario,
                    "With --random: write the generated scenario here as YAML (editable, "
                    "simulates like any scenario file)");
    cmd->add_option("--metadata", o->metadata,
                    "With --random: simulate the sensor of this metadata JSON instead of a drawn "
                    "built-in model (lidar mode and profile are still drawn)");
    cmd->add_option("--model", o->model,
                    "With --random: ideal (default) or ouster: the fitted sensor model and "
                    "realistic clothing (some persons in black, some with retro-reflective "
                    "stripes); the scene is otherwise the seed's default one")
        ->transform(CLI::CheckedTransformer(
            std::map<std::string, sim::SensorModel>{{"ideal", sim::SensorModel::Ideal},
                                                    {"ouster", sim::SensorModel::Ouster}},
            CLI::ignore_case));
    const std::map<std::string, sim::Traffic> traffic{{"mixed", sim::Traffic::Mixed},
                                                      {"doorways", sim::Traffic::Doorways}};
    cmd->add_option("--traffic", o->traffic,
                    "With --random: mixed (the usual behaviours) or doorways (4-10 persons "
                    "walking in through the doorways, most leaving again; docs/zones.md)")
        ->transform(CLI::CheckedTransformer(traffic, CLI::ignore_case));
    cmd->add_option("--out", o->out, "Output capture (pcap)");
    cmd->add_option("--truth", o->truth, "Per-frame truth, JSON lines");
    cmd->add_option("--meta-out", o->meta, "Sensor metadata JSON of the simulated sensor");
    cmd->add_option("--frames", o->frames, "Simulate only the first N frames")->check(kNonNegative);
    cmd->add_option("--seed", o->seed, "Noise seed; same file + seed = same bytes")->default_val(1);
    cmd->add_flag("-q,--quiet", o->quiet, "No summary line on stderr");
    cmd->callback([o, &exit_code] { exit_code = run_sim(*o); });
}

}  // namespace persontrack::cli
