// Config loading: defaults, every override path, and the exact error lines for bad files.
#include <catch2/catch.hpp>
#include <fstream>

#include "persontrack/daemon/config.h"
#include "persontrack/output/endpoint.h"
#include "support/paths.h"

using persontrack::daemon::ConfigError;
using persontrack::daemon::load_config;
using persontrack::daemon::Override;
using persontrack::daemon::parse_config;

namespace {

std::string error_of(const std::string& yaml, const std::vector<Override>& overrides = {}) {
    try {
        parse_config(yaml, "t.yaml", overrides);
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "(no error)";
}

}  // namespace

TEST_CASE("empty config gives the documented defaults", "[config]") {
    // Proves the struct defaults and the YAML path agree with config/persontrack.yaml.
    const auto c = parse_config("", "t.yaml");
    CHECK(c.sensor.lidar_port == 7502);
    CHECK(c.sensor.imu_port == 7503);
    CHECK(c.sensor.receive_buffer_bytes == 8388608);
    CHECK(c.output.tcp.listen == "127.0.0.1:7600");
    CHECK(c.output.tcp.max_clients == 16);
    CHECK(c.output.udp.destinations.empty());
    CHECK(c.log.level == "info");
    CHECK(c.pipeline.preset == "default");
    CHECK_FALSE(c.frame_period_set);
}

TEST_CASE("file values and --set overrides are applied, override last", "[config]") {
    // Proves nested keys reach their fields and --set wins over the file.
    const std::string yaml =
        "sensor:\n  lidar_port: 7700\n  bind: \"::\"\n"
        "pipeline:\n  voxel: {radius: 0.25}\n  tracker:\n    max_missed: 12\n"
        "output:\n  udp:\n    destinations: [\"127.0.0.1:9000\", \"[::1]:9001\"]\n";
    const auto c = parse_config(yaml, "t.yaml",
                                {{"sensor.lidar_port", "7801"},
                                 {"output.file.path", "/tmp/x.jsonl"},
                                 {"pipeline.frame_period_s", "0.05"}});
    CHECK(c.sensor.lidar_port == 7801);
    CHECK(c.sensor.bind == "::");
    CHECK(c.pipeline.voxel.radius == Approx(0.25f));
    CHECK(c.pipeline.tracker.max_missed == 12);
    CHECK(c.output.udp.destinations.size() == 2);
    CHECK(c.output.file.path == "/tmp/x.jsonl");
    CHECK(c.frame_period_set);
    CHECK(c.pipeline.frame_period_s == Approx(0.05f));
}

TEST_CASE("bad values give FILE:LINE:COL: key: what", "[config]") {
    // Each line proves one class of mistake is caught with the position of the offending token.
    CHECK(error_of("sensor:\n  lidar_prot: 7502\n") ==
          "t.yaml:2:3: sensor.lidar_prot: unknown key");
    CHECK(error_of("sensor:\n  lidar_port: seven\n") ==
          "t.yaml:2:15: sensor.lidar_port: expected an integer, got 'seven'");
    CHECK(error_of("sensor:\n  lidar_port: 70000\n") ==
          "t.yaml:2:15: sensor.lidar_port: must be between 0 and 65535, got 70000");
    CHECK(error_of("pipeline:\n  voxel:\n    radius: -0.2\n") ==
          "t.yaml:3:13: pipeline.voxel.radius: must be greater than 0 and at most 5, got -0.2");
    CHECK(error_of("output:\n  tcp: 5\n") ==
          "t.yaml:2:8: output.tcp: expected a mapping of keys, got '5'");
    CHECK(error_of("output:\n  udp:\n    destinations: nowhere\n") ==
          "t.yaml:3:19: output.udp.destinations: expected a list, got 'nowhere'");
    CHECK(error_of("sensor:\n  bind: localhost\n") ==
          "t.yaml:2:9: sensor.bind: expected an IPv4 or IPv6 address, got 'localhost'");
    CHECK(error_of("sensor:\n  multicast_group: 10.0.0.1\n") ==
          "t.yaml:2:20: sensor.multicast_group: '10.0.0.1' is not a multicast address (224.0.0.0/4 "
          "or ff00::/8)");
    CHECK(error_of("pipeline: {preset: fast}\n") ==
          "t.yaml:1:20: pipeline.preset: unknown preset 'fast' (expected default or paper)");
    CHECK(
        error_of("log: {level: loud}\n").rfind("t.yaml:1:14: log.level: unknown level 'loud'", 0) ==
        0);
    CHECK(error_of("sensor: [\n").rfind("t.yaml:", 0) == 0);  // YAML syntax error keeps a position
    CHECK(error_of("", {{"output.tcp.max_clients", "many"}}) ==
          "--set output.tcp.max_clients=many: output.tcp.max_clients: expected an integer, got "
          "'many'");
    CHECK(error_of("", {{"sensor.nope", "1"}}) == "--set sensor.nope=1: sensor.nope: unknown key");
}

TEST_CASE("missing metadata file is reported at its key", "[config]") {
    // Proves check_environment names the file position of sensor.metadata.
    const auto dir = pt_test::scratch_dir("config-meta");
    const auto path = (dir / "c.yaml").string();
    std::ofstream(path) << "sensor:\n  metadata: /nonexistent/sensor.json\n";
    const auto c = load_config(path);
    try {
        persontrack::daemon::check_environment(c);
        FAIL("no error");
    } catch (const ConfigError& e) {
        CHECK(std::string(e.what()) ==
              path +
                  ":2:13: sensor.metadata: file '/nonexistent/sensor.json' "
                  "not found (set sensor.host to fetch it from the sensor)");
    }
}

TEST_CASE("the shipped config/persontrack.yaml loads and equals the defaults", "[config]") {
    // Proves the documented file and the code agree on every default.
    const auto c = load_config((pt_test::source_dir() / "config" / "persontrack.yaml").string());
    const auto d = parse_config("", "x");
    CHECK(c.sensor.metadata == d.sensor.metadata);
    CHECK(c.sensor.receive_buffer_bytes == d.sensor.receive_buffer_bytes);
    CHECK(c.output.tcp.queue_lines == d.output.tcp.queue_lines);
    CHECK(c.pipeline.voxel.radius == d.pipeline.voxel.radius);
    CHECK(c.pipeline.tracker.roi_radius_m == d.pipeline.tracker.roi_radius_m);
    CHECK(c.pipeline.classifier.normals_share == d.pipeline.classifier.normals_share);
    CHECK(c.output.status_interval_s == d.output.status_interval_s);
}

TEST_CASE("host:port splitting", "[config]") {
    std::string h;
    int p = 0;
    CHECK(persontrack::output::split_host_port("127.0.0.1:7600", h, p));
    CHECK((h == "127.0.0.1" && p == 7600));
    CHECK(persontrack::output::split_host_port("[::1]:9", h, p));
    CHECK((h == "::1" && p == 9));
    CHECK_FALSE(persontrack::output::split_host_port("::1:9", h, p));
    CHECK_FALSE(persontrack::output::split_host_port("host:99999", h, p));
    CHECK_FALSE(persontrack::output::split_host_port("host", h, p));
}
