// Each subcommand of the persontrack toolkit registers itself on the app; one file per command.
#pragma once

#include <CLI/CLI.hpp>

namespace persontrack::cli {

// Each add_* adds a subcommand whose callback stores its exit code in exit_code.
void add_info(CLI::App& app, int& exit_code);
void add_digest(CLI::App& app, int& exit_code);
void add_dump(CLI::App& app, int& exit_code);
void add_bench(CLI::App& app, int& exit_code);
void add_eval(CLI::App& app, int& exit_code);
void add_replay(CLI::App& app, int& exit_code);
void add_sim(CLI::App& app, int& exit_code);
void add_render(CLI::App& app, int& exit_code);
void add_sensor_replay(CLI::App& app, int& exit_code);
void add_sensor_config(CLI::App& app, int& exit_code);
void add_scan_stats(CLI::App& app, int& exit_code);
void add_counts(CLI::App& app, int& exit_code);
void add_fuse(CLI::App& app, int& exit_code);

}  // namespace persontrack::cli
