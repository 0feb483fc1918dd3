// persontrackd: the daemon beside the sensor (docs/design.md, docs/config.md); all in pt_daemon.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "persontrack/daemon/config.h"
#include "persontrack/daemon/config_doc.h"
#include "persontrack/daemon/daemon.h"
#include "persontrack/daemon/logging.h"
#include "persontrack/exit_codes.h"

namespace pd = persontrack::daemon;

namespace {

struct Args {
    std::string config_path, replay, rate = "1";
    std::vector<std::string> sets;
    bool check = false, loop = false, settings = false, settings_yaml = false;
};

void add_options(CLI::App& app, Args& a) {
    app.set_version_flag("--version", PERSONTRACK_VERSION);
    app.add_option("-c,--config", a.config_path, "YAML config (see config/persontrack.yaml)");
    app.add_flag(
        "--check-config", a.check,
        "validate the config and load the metadata file (or --replay's X.json) as the "
        "start would (and the output.mqtt files), then exit (0 ok, 78 config or an unreadable "
        "MQTT file, 65 bad metadata, 66 missing)");
    app.add_option("--set", a.sets, "override one key: key.path=value (repeatable)");
    app.add_option("--replay", a.replay,
                   "feed FILE.pcap through the daemon instead of UDP sockets");
    app.add_option("--rate", a.rate, "replay speed: a factor of capture time, or max")
        ->capture_default_str();
    app.add_flag("--loop", a.loop, "replay the capture over and over");
    app.add_flag("--settings", a.settings,
                 "list every pipeline.* key: default, paper preset's value, range, unit, meaning");
    app.add_flag(
        "--settings-yaml", a.settings_yaml,
        "print the pipeline reference of config/persontrack.yaml (tools/gen-config-pipeline)");
    app.footer("Every pipeline setting, its default and meaning: persontrackd --settings");
}

// --rate: a factor > 0, or max (0: as fast as possible); false for anything else.
bool parse_rate(const std::string& rate, double& out) {
    if (rate == "max") {
        out = 0;
        return true;
    }
    try {
        size_t used = 0;
        out = std::stod(rate, &used);
        return used == rate.size() && out > 0;
    } catch (const std::exception&) {
        return false;
    }
}

// --check-config: the metadata too, with the message and exit code start-up would give.
int check_config(const pd::DaemonConfig& config, const Args& a) {
    try {
        const std::string meta = pd::check_metadata(config, a.replay);
        std::cout << (a.config_path.empty() ? "<defaults>" : a.config_path) << ": ok (" << meta
                  << ")\n";
    } catch (const pd::DaemonError& e) {
        std::cerr << "persontrackd: " << e.what() << "\n";
        return e.exit_code;
    }
    return persontrack::kExitOk;
}

int run_daemon(const pd::DaemonConfig& config, const pd::DaemonOptions& options) {
    pd::setup_logging(config.log.level, pd::started_by_journald());
    try {
        pd::Daemon daemon(config, options);
        return daemon.run();
    } catch (const pd::DaemonError& e) {
        spdlog::critical("{}", e.what());
        return e.exit_code;
    } catch (const std::exception& e) {
        spdlog::critical("{}", e.what());
        return persontrack::kExitSoftware;
    }
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"persontrackd: Ouster lidar person tracking daemon; streams tracks as JSON lines"};
    Args a;
    add_options(app, a);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e);
        return rc == 0 ? 0 : persontrack::kExitUsage;
    }
    if (a.settings || a.settings_yaml) {
        std::cout << (a.settings ? pd::pipeline_settings_help() : pd::pipeline_settings_yaml());
        return 0;
    }
    pd::DaemonOptions options;
    options.config_path = a.config_path;
    options.replay_path = a.replay;
    options.replay_loop = a.loop;
    if (!parse_rate(a.rate, options.replay_rate)) {
        std::cerr << "persontrackd: --rate " << a.rate << ": expected a number > 0 or max\n";
        return persontrack::kExitUsage;
    }
    pd::DaemonConfig config;
    try {
        for (const auto& s : a.sets) options.overrides.push_back(pd::parse_override(s));
        config = pd::load_config(a.config_path, options.overrides);
        if (a.replay.empty()) pd::check_environment(config);
        pd::check_mqtt_files(config);
    } catch (const pd::ConfigError& e) {
        std::cerr << "persontrackd: " << e.what() << "\n";
        return persontrack::kExitConfig;
    }
    return a.check ? check_config(config, a) : run_daemon(config, options);
}
