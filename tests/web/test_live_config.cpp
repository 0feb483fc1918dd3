// output.http.* parse and validate like the other keys: off by default, the shipped file agrees,
// a bad value names file, line and key; restart-only on SIGHUP.
#include <algorithm>
#include <catch2/catch.hpp>

#include "persontrack/daemon/config.h"
#include "persontrack/output/prometheus.h"
#include "support/paths.h"

using persontrack::daemon::ConfigError;
using persontrack::daemon::parse_config;

TEST_CASE("output.http: defaults, the shipped file, ranges and errors", "[web][config]") {
    const auto d = parse_config("", "x");
    CHECK(d.output.http.listen.empty());  // the live view is off unless asked for
    CHECK(d.output.http.max_fps == 10);
    CHECK(d.output.http.max_clients == 8);
    const auto shipped = persontrack::daemon::load_config(
        (pt_test::source_dir() / "config" / "persontrack.yaml").string());
    CHECK(shipped.output.http.listen == d.output.http.listen);
    CHECK(shipped.output.http.max_fps == d.output.http.max_fps);
    CHECK(shipped.output.http.max_clients == d.output.http.max_clients);

    const auto c = parse_config(
        "output:\n  http:\n    listen: \"127.0.0.1:7680\"\n    max_fps: 5\n    max_clients: 3\n",
        "f.yaml");
    CHECK(c.output.http.listen == "127.0.0.1:7680");
    CHECK(c.output.http.max_fps == 5);
    CHECK(c.output.http.max_clients == 3);

    const auto error = [](const std::string& yaml) {
        try {
            parse_config(yaml, "f.yaml");
        } catch (const ConfigError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    CHECK(error("output:\n  http:\n    listen: nohost\n")
              .rfind("f.yaml:3:13: output.http.listen:", 0) == 0);
    CHECK(
        error("output:\n  http:\n    max_fps: 0\n").rfind("f.yaml:3:14: output.http.max_fps:", 0) ==
        0);
    CHECK(error("output:\n  http:\n    max_clients: 100000\n").find("output.http.max_clients") !=
          std::string::npos);

    auto fresh = c;
    fresh.given["output.http.max_fps"] = "7";
    const auto keys = persontrack::daemon::restart_keys_changed(c, fresh);
    CHECK(std::find(keys.begin(), keys.end(), "output.http.max_fps") != keys.end());
}

TEST_CASE("Prometheus histograms are cumulative with +Inf equal to the count", "[web]") {
    auto h = persontrack::output::make_histogram({0.001, 0.01});
    for (double v : {0.0005, 0.002, 0.002, 5.0}) persontrack::output::add(h, v);
    std::string out;
    persontrack::output::histogram_samples(out, "x_seconds", "", h);
    CHECK(out.rfind("x_seconds_bucket{le=\"0.001\"} 1\n"
                    "x_seconds_bucket{le=\"0.01\"} 3\n"
                    "x_seconds_bucket{le=\"+Inf\"} 4\n"
                    "x_seconds_sum 5.004",
                    0) == 0);
    CHECK(out.find("\nx_seconds_count 4\n") != std::string::npos);
    CHECK(persontrack::output::label_pair("zone", "a\"b\\c\nd") == "zone=\"a\\\"b\\\\c\\nd\"");
}
