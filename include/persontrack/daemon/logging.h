// spdlog set-up: journald-friendly "<N>message" lines when started by systemd (JOURNAL_STREAM
// set), "persontrackd: [level] message" on stderr otherwise; and rate-limited log lines, so no
// peer can fill the journal with one repeating warning.
#pragma once

#include <spdlog/common.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace persontrack::daemon {

// level: trace, debug, info, warn, error, critical, off (validated by the config).
void setup_logging(const std::string& level, bool journald);
bool started_by_journald();  // JOURNAL_STREAM names our stderr
void set_log_level(const std::string& level);

// Holds back repeats of a log line: the first occurrence of a key is logged, then at most one
// line per period, "<message> (repeated N times in the last 10 s)" where N counts the
// occurrences since the previous line of that key (this one included). Thread-safe.
class LogLimiter {
public:
    using Clock = std::function<std::chrono::steady_clock::time_point()>;
    static constexpr std::chrono::seconds kPeriod{10};

    // clock: injectable for tests; steady_clock::now when empty.
    explicit LogLimiter(Clock clock = {}, std::chrono::steady_clock::duration period = kPeriod);

    // The line to log for this occurrence of key now, or nullopt when it is held back (counted).
    std::optional<std::string> admit(const std::string& key, const std::string& message);
    // Summaries of keys held back whose period has ended with no new occurrence since; each
    // "<last message> (repeated N times in the last P s)". Call now and then (a timer).
    struct Due {
        std::string key, line;
    };
    std::vector<Due> due();

private:
    struct Entry {
        std::chrono::steady_clock::time_point logged;  // when its last line was logged
        uint64_t held = 0;                             // occurrences since that line
        std::string message;                           // the newest held-back text
    };
    std::string summary(const Entry& e, uint64_t n, std::chrono::steady_clock::time_point now);
    void forget_stale(std::chrono::steady_clock::time_point now);

    Clock clock_;
    std::chrono::steady_clock::duration period_;
    std::mutex mutex_;
    std::unordered_map<std::string, Entry> entries_;
};

// The daemon's limiter: logs message at level through spdlog unless key was logged within the
// last 10 s (then it is counted and summarised later). key: a fixed name of the condition, e.g.
// "sensor-restart", not the message (whose numbers change).
void log_limited(spdlog::level::level_enum level, const std::string& key,
                 const std::string& message);
// Logs the summaries whose period ended (the input thread's counters timer calls it).
void flush_limited_logs();

}  // namespace persontrack::daemon
