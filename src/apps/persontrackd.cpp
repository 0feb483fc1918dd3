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

int main(int argc, char** argv) {
    CLI::App app{"persontrackd: Ouster lidar person tracking daemon; streams tracks as JSON lines"};
    app.set_version_flag("--version", PERSONTRACK_VERSION);
    std::string config_path, replay, rate = "1";
    std::vector<std::string> sets;
    bool check = false, loop = false, settings = false, settings_yaml = false;
    app.add_option("-c,--config", config_path, "YAML config (see config/persontrack.yaml)");
    app.add_flag("--check-config", check,
                 "validate the config and load the metadata file (or --replay's X.json) as the "
                 "start would, then exit (0 ok, 78 config, 65 bad metadata, 66 missing)");
    app.add_option("--set", sets, "override one key: key.path=value (repeatable)");
    app.add_option("--replay", replay, "feed FILE.pcap through the daemon instead of UDP sockets");
    app.add_option("--rate", rate, "replay speed: a factor of capture time, or max")
        ->capture_default_str();
    app.add_flag("--loop", loop, "replay the capture over and over");
    app.add_flag("--settings", settings,
                 "list every pipeline.* key: default, paper preset's value, range, unit, meaning");
    app.add_flag(
        "--settings-yaml", settings_yaml,
        "print the pipeline reference of config/persontrack.yaml (tools/gen-config-pipeline)");
    app.footer("Every pipeline setting, its default and meaning: persontrackd --settings");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e);
        return rc == 0 ? 0 : persontrack::kExitUsage;
    }
    if (settings || settings_yaml) {
        std::cout << (settings ? pd::pipeline_settings_help() : pd::pipeline_settings_yaml());
        return 0;
    }

    pd::DaemonOptions options;
    options.config_path = config_path;
    options.replay_path = replay;
    options.replay_loop = loop;
    if (rate == "max") {
        options.replay_rate = 0;
    } else {
        try {
            size_t used = 0;
            options.replay_rate = std::stod(rate, &used);
            if (used != rate.size() || options.replay_rate <= 0) throw std::invalid_argument(rate);
        } catch (const std::exception&) {
            std::cerr << "persontrackd: --rate " << rate << ": expected a number > 0 or max\n";
            return persontrack::kExitUsage;
        }
    }

    pd::DaemonConfig config;
    try {
        for (const auto& s : sets) options.overrides.push_back(pd::parse_override(s));
        config = pd::load_config(config_path, options.overrides);
        if (replay.empty()) pd::check_environment(config);
    } catch (const pd::ConfigError& e) {
        std::cerr << "persontrackd: " << e.what() << "\n";
        return persontrack::kExitConfig;
    }
    if (check) {  // the metadata too, with the message and exit code start-up would give
        try {
            const std::string meta = pd::check_metadata(config, replay);
            std::cout << (config_path.empty() ? "<defaults>" : config_path) << ": ok (" << meta
                      << ")\n";
        } catch (const pd::DaemonError& e) {
            std::cerr << "persontrackd: " << e.what() << "\n";
            return e.exit_code;
        }
        return persontrack::kExitOk;
    }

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
