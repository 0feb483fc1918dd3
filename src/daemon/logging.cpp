// Logging to stderr; journald reads "<N>" prefixes as syslog priorities and adds its own time.
#include "persontrack/daemon/logging.h"

#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace persontrack::daemon {
namespace {

// sd-daemon(3) priorities: <3> error ... <7> debug.
class PriorityFlag : public spdlog::custom_flag_formatter {
public:
    void format(const spdlog::details::log_msg& msg, const std::tm&,
                spdlog::memory_buf_t& dest) override {
        static const char* prefix[] = {"<7>", "<7>", "<6>", "<4>", "<3>", "<2>", "<6>"};
        const auto lvl = static_cast<size_t>(msg.level);
        const char* p = prefix[lvl < 7 ? lvl : 6];
        dest.append(p, p + 3);
    }
    std::unique_ptr<custom_flag_formatter> clone() const override {
        return std::make_unique<PriorityFlag>();
    }
};

}  // namespace

bool started_by_journald() {
    // JOURNAL_STREAM is "DEV:INODE" of the journal socket; only trust it if stderr is that socket.
    const char* js = std::getenv("JOURNAL_STREAM");
    if (!js || !*js) return false;
    unsigned long long dev = 0, ino = 0;
    if (std::sscanf(js, "%llu:%llu", &dev, &ino) != 2) return false;
    struct stat st {};
    if (fstat(2, &st) != 0) return false;
    return static_cast<unsigned long long>(st.st_dev) == dev &&
           static_cast<unsigned long long>(st.st_ino) == ino;
}

void set_log_level(const std::string& level) { spdlog::set_level(spdlog::level::from_str(level)); }

void setup_logging(const std::string& level, bool journald) {
    auto logger = spdlog::stderr_logger_st("persontrackd");
    auto formatter = std::make_unique<spdlog::pattern_formatter>();
    if (journald) {
        formatter->add_flag<PriorityFlag>('*').set_pattern("%*%v");
    } else {
        formatter->set_pattern("persontrackd: [%l] %v");
    }
    logger->set_formatter(std::move(formatter));
    logger->flush_on(spdlog::level::trace);
    spdlog::set_default_logger(logger);
    set_log_level(level);
}

LogLimiter::LogLimiter(Clock clock, std::chrono::steady_clock::duration period)
    : clock_(clock ? std::move(clock) : Clock(&std::chrono::steady_clock::now)), period_(period) {}

std::string LogLimiter::summary(const Entry& e, uint64_t n,
                                std::chrono::steady_clock::time_point now) {
    const double s = std::chrono::duration<double>(now - e.logged).count();
    return e.message + " (repeated " + std::to_string(n) + (n == 1 ? " time" : " times") +
           " in the last " + std::to_string(static_cast<long long>(std::floor(s))) + " s)";
}

// Keys logged long ago with nothing held back carry no state worth keeping (bounds the map
// should a caller build keys from peer data).
void LogLimiter::forget_stale(std::chrono::steady_clock::time_point now) {
    if (entries_.size() < 256) return;
    for (auto it = entries_.begin(); it != entries_.end();)
        it = (it->second.held == 0 && now - it->second.logged >= period_) ? entries_.erase(it)
                                                                          : std::next(it);
}

std::optional<std::string> LogLimiter::admit(const std::string& key, const std::string& message) {
    const auto now = clock_();
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = entries_.find(key);
    if (it == entries_.end()) {
        forget_stale(now);
        entries_.emplace(key, Entry{now, 0, message});
        return message;
    }
    Entry& e = it->second;
    e.message = message;
    if (now - e.logged < period_) {
        ++e.held;
        return std::nullopt;
    }
    std::string line = e.held == 0 ? message : summary(e, e.held + 1, now);
    e.logged = now;
    e.held = 0;
    return line;
}

std::vector<LogLimiter::Due> LogLimiter::due() {
    const auto now = clock_();
    std::vector<Due> lines;
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [key, e] : entries_) {
        if (e.held == 0 || now - e.logged < period_) continue;
        lines.push_back({key, summary(e, e.held, now)});
        e.logged = now;
        e.held = 0;
    }
    return lines;
}

namespace {

struct Limited {
    LogLimiter limiter;
    std::mutex mutex;  // level of each key's held lines, for due()
    std::unordered_map<std::string, spdlog::level::level_enum> levels;
};

Limited& limited() {
    static Limited l;
    return l;
}

}  // namespace

void log_limited(spdlog::level::level_enum level, const std::string& key,
                 const std::string& message) {
    Limited& l = limited();
    {
        std::lock_guard<std::mutex> lock(l.mutex);
        l.levels[key] = level;
    }
    if (auto line = l.limiter.admit(key, message)) spdlog::log(level, "{}", *line);
}

void flush_limited_logs() {
    Limited& l = limited();
    for (const auto& d : l.limiter.due()) {
        spdlog::level::level_enum level = spdlog::level::warn;
        {
            std::lock_guard<std::mutex> lock(l.mutex);
            if (auto it = l.levels.find(d.key); it != l.levels.end()) level = it->second;
        }
        spdlog::log(level, "{}", d.line);
    }
}

}  // namespace persontrack::daemon
