// The rate limiter for repeating log lines (daemon/logging.h): with a clock the test moves, a
// key's first line is logged, its repeats within 10 s are held back and counted, and the next
// line after the period says how many it stands for. No sleeps: the clock is injected.
#include <catch2/catch.hpp>

#include "persontrack/daemon/logging.h"

using persontrack::daemon::LogLimiter;
using namespace std::chrono_literals;

namespace {

struct FakeClock {
    std::chrono::steady_clock::time_point now{};
    LogLimiter::Clock fn() {
        return [this] { return now; };
    }
};

}  // namespace

TEST_CASE("log limiter: first line logged, repeats within 10 s held, then one summary line",
          "[logging]") {
    FakeClock clock;
    LogLimiter lim(clock.fn());
    REQUIRE(lim.admit("restart", "sensor restarted") == std::string("sensor restarted"));
    int logged = 0;
    for (int i = 0; i < 999; ++i) {  // 1000 occurrences in 9.99 s
        clock.now += 10ms;
        logged += lim.admit("restart", "sensor restarted").has_value();
    }
    CHECK(logged == 0);
    CHECK(lim.due().empty());  // the period has not ended yet
    clock.now += 10ms;         // 10.00 s after the first line
    const auto line = lim.admit("restart", "sensor restarted");
    REQUIRE(line.has_value());
    CHECK(*line == "sensor restarted (repeated 1000 times in the last 10 s)");
    CHECK_FALSE(lim.admit("restart", "sensor restarted").has_value());  // a new period began
}

TEST_CASE("log limiter: keys are independent, and a lone repeat after the period is plain",
          "[logging]") {
    FakeClock clock;
    LogLimiter lim(clock.fn());
    CHECK(lim.admit("a", "A").has_value());
    CHECK(lim.admit("b", "B").has_value());  // another key is not held back by "a"
    CHECK_FALSE(lim.admit("a", "A").has_value());
    CHECK_FALSE(lim.admit("b", "B").has_value());
    clock.now += 11s;
    CHECK(*lim.admit("a", "A") == "A (repeated 2 times in the last 11 s)");
    clock.now += 30s;  // nothing held back since: the next one is logged as it is
    CHECK(*lim.admit("a", "A again") == "A again");
}

TEST_CASE("log limiter: due() summarises held repeats once their period ends, then forgets",
          "[logging]") {
    FakeClock clock;
    LogLimiter lim(clock.fn());
    lim.admit("bad", "bad packet 1");
    clock.now += 1s;
    lim.admit("bad", "bad packet 2");
    lim.admit("bad", "bad packet 3");  // the newest text is the one summarised
    clock.now += 9s;
    const auto due = lim.due();
    REQUIRE(due.size() == 1);
    CHECK(due[0].key == "bad");
    CHECK(due[0].line == "bad packet 3 (repeated 2 times in the last 10 s)");
    CHECK(lim.due().empty());  // said once
    clock.now += 10s;
    CHECK(lim.due().empty());  // nothing held back: no line
    CHECK(lim.admit("bad", "bad packet 4").has_value());
}

TEST_CASE("log limiter: a peer-driven flood of one key gives one line per 10 s", "[logging]") {
    FakeClock clock;
    LogLimiter lim(clock.fn());
    int lines = 0;
    for (int i = 0; i < 60 * 5000; ++i) {  // 5000 per second for a minute
        clock.now += 200us;
        lines += lim.admit("junk", "junk").has_value();
        if (i % 1000 == 0) lines += int(lim.due().size());
    }
    CHECK(lines >= 6);  // the first, then one per period: repeats are still reported
    CHECK(lines <= 7);
}
