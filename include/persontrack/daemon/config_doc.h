// The reference of the pipeline settings, written from the settings table: the commented part
// of config/persontrack.yaml's `pipeline:` section, and the list `persontrackd --settings` prints.
#pragma once

#include <string>

namespace persontrack::daemon {

// Every setting but frame_period_s (documented by hand above it) as "# meaning (unit; range;
// paper: value)" and "# key: default" lines, two spaces in, grouped by section.
std::string pipeline_settings_yaml();
// One entry per setting: "pipeline.key = default (paper: value)", then range, unit and meaning.
std::string pipeline_settings_help();

}  // namespace persontrack::daemon
