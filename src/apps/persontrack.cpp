// persontrack: the offline toolkit (inspect, decode, simulate, replay, evaluate, benchmark).
#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "persontrack/exit_codes.h"

int main(int argc, char** argv) {
    CLI::App app{"persontrack: Ouster lidar person tracking toolkit (see `persontrack COMMAND --help`)"};
    app.set_version_flag("--version", PERSONTRACK_VERSION);
    app.require_subcommand(1);
    int exit_code = persontrack::kExitOk;
    persontrack::cli::add_info(app, exit_code);
    persontrack::cli::add_digest(app, exit_code);
    persontrack::cli::add_dump(app, exit_code);
    persontrack::cli::add_bench(app, exit_code);
    persontrack::cli::add_eval(app, exit_code);
    persontrack::cli::add_replay(app, exit_code);
    persontrack::cli::add_sim(app, exit_code);
    persontrack::cli::add_render(app, exit_code);
    persontrack::cli::add_sensor_replay(app, exit_code);
    persontrack::cli::add_sensor_config(app, exit_code);
    persontrack::cli::add_scan_stats(app, exit_code);
    persontrack::cli::add_counts(app, exit_code);
    persontrack::cli::add_fuse(app, exit_code);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e);
        return rc == 0 ? 0 : persontrack::kExitUsage;
    }
    return exit_code;
}
