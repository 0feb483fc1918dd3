// spdlog set-up: journald-friendly "<N>message" lines when started by systemd (JOURNAL_STREAM
// set), "persontrackd: [level] message" on stderr otherwise.
#pragma once

#include <string>

namespace persontrack::daemon {

// level: trace, debug, info, warn, error, critical, off (validated by the config).
void setup_logging(const std::string& level, bool journald);
bool started_by_journald();  // JOURNAL_STREAM names our stderr
void set_log_level(const std::string& level);

}  // namespace persontrack::daemon
