// First contact with a sensor: sensor.configure at persontrackd start and `persontrack
// sensor-config`, against a fake sensor HTTP API on loopback (tests/daemon/fake_sensor.h) that
// serves real FW 2.5 and FW 3.0 metadata and config shapes, refuses what a sensor refuses, and
// can stay silent. Each case checks what was POSTed: only the keys whose value differs.
#include <algorithm>
#include <boost/asio/ip/udp.hpp>
#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "daemon/fake_sensor.h"
#include "daemon/line_client.h"
#include "daemon/loopback_daemon.h"
#include "daemon/process.h"
#include "persontrack/daemon/config.h"
#include "persontrack/daemon/sensor_configure.h"
#include "persontrack/exit_codes.h"
#include "persontrack/ouster/packet_format.h"
#include "support/paths.h"

using json = nlohmann::json;
using pt_test::FakeSensor;
using pt_test::Firmware;

namespace {

json sample_metadata(const std::string& name) {
    std::ifstream in(pt_test::samples_dir() / "metadata" / name);
    return json::parse(in);
}

struct Fixture {
    const char* file;
    Firmware fw;
};
// FW 2.5.0 (RNG19_RFL8_SIG16_NIR16) and FW 3.0.1 (..._DUAL), both OS-1-128 at 1024x10.
const Fixture kFirmwares[] = {{"2_5_0_os-992146000760-128.json", Firmware::V2},
                              {"3_0_1_os-122246000293-128.json", Firmware::V3}};

// A UDP port free right now on 127.0.0.1 (the daemon binds it a moment later).
int free_udp_port() {
    boost::asio::io_context io;
    boost::asio::ip::udp::socket s(io, {boost::asio::ip::make_address("127.0.0.1"), 0});
    return s.local_endpoint().port();
}

std::string critical_line(const std::string& log) {
    std::istringstream in(log);
    for (std::string line; std::getline(in, line);)
        if (line.find("[critical]") != std::string::npos) return line;
    return "";
}

int count_lines(const std::string& log, const std::string& what) {
    std::istringstream in(log);
    int n = 0;
    for (std::string line; std::getline(in, line);) n += line.find(what) != std::string::npos;
    return n;
}

struct Ports {
    int lidar = free_udp_port(), imu = free_udp_port();
};

std::vector<std::string> configure_args(const FakeSensor& s, const Ports& p,
                                        std::vector<std::string> extra = {}) {
    std::vector<std::string> a = {"--set", "sensor.configure=true",
                                  "--set", "sensor.host=" + s.host(),
                                  "--set", "sensor.http_timeout_s=2",
                                  "--set", "sensor.lidar_port=" + std::to_string(p.lidar),
                                  "--set", "sensor.imu_port=" + std::to_string(p.imu)};
    a.insert(a.end(), extra.begin(), extra.end());
    return pt_test::loopback_daemon_args("/nonexistent/sensor.json", a);
}

// The value column of KEY's row in sensor-config's table ("  KEY   VALUE").
std::string table_value(const std::string& table, const std::string& key) {
    std::istringstream in(table);
    for (std::string line; std::getline(in, line);)
        if (line.rfind("  " + key + " ", 0) == 0) {
            const auto v = line.find_first_not_of(' ', key.size() + 2);
            return v == std::string::npos ? "" : line.substr(v);
        }
    return "(no row " + key + ")";
}

struct Run {
    int rc = -1;
    std::string out, err;
};

// persontrack ARGS with stdout and stderr apart (--json output must be stdout alone).
Run cli(const std::string& args) {
    const auto err = pt_test::scratch_dir("sensor-config") / "stderr.txt";
    const std::string cmd = pt_test::persontrack_bin() + " " + args + " 2>" + err.string();
    Run r;
    FILE* p = popen(cmd.c_str(), "r");
    REQUIRE(p);
    char buf[65536];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
    const int status = pclose(p);
    r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream in(err);
    std::stringstream ss;
    ss << in.rdbuf();
    r.err = ss.str();
    return r;
}

}  // namespace

TEST_CASE("sensor config keys: only what differs, in the sensor's own names", "[sensor-config]") {
    // Proves the comparison treats 7502 and "7502" alike and keeps keys the sensor lacks, and
    // that FW 2.1's config (udp_ip, no profile key) gets udp_ip and no LEGACY profile.
    using persontrack::daemon::changed_keys;
    CHECK(changed_keys(json{{"udp_port_lidar", 7502}}, json{{"udp_port_lidar", "7502"}}).empty());
    CHECK(changed_keys(json{{"a", 1}}, json{{"a", 2}, {"b", "x"}}) == json{{"a", 2}, {"b", "x"}});
    CHECK(changed_keys(json{{"lidar_mode", "1024x10"}}, json{{"lidar_mode", "1024x10"}}).empty());

    PT_REQUIRE_SAMPLES();
    const json fw21 = sample_metadata("2_1_2_os1-991913000010-64.json")["config_params"];
    REQUIRE(!fw21.contains("udp_profile_lidar"));
    persontrack::daemon::SensorConfig s;
    s.udp_dest = "10.1.2.3";
    s.udp_profile_lidar = "LEGACY";
    s.lidar_mode = "512x10";
    const auto a = persontrack::daemon::parse_sensor_address("127.0.0.1");
    const json w = persontrack::daemon::wanted_sensor_config(s, a, fw21);
    CHECK(w == json{{"udp_dest", "10.1.2.3"},  // FW 2.1.2 has both names; udp_dest wins
                    {"udp_port_lidar", 7502},
                    {"udp_port_imu", 7503},
                    {"operating_mode", "NORMAL"},
                    {"lidar_mode", "512x10"}});
    json fw20 = fw21;
    fw20.erase("udp_dest");
    CHECK(persontrack::daemon::wanted_sensor_config(s, a, fw20).contains("udp_ip"));
    s.udp_profile_lidar = "RNG15_RFL8_NIR8";  // asked for: sent, and the sensor judges it
    CHECK(persontrack::daemon::wanted_sensor_config(s, a, fw21)["udp_profile_lidar"] ==
          "RNG15_RFL8_NIR8");
}

TEST_CASE("sensor.udp_profile_lidar takes every lidar profile the decoder reads",
          "[sensor-config][config]") {
    // Proves the key's choices are the decoder's table (kProfiles): each of its names loads and
    // is what the daemon would POST, a name outside it is refused with the list, naming the
    // zone-monitor and FuSa profiles of FW 3.x too.
    for (const persontrack::ouster::ProfileSpec& spec : persontrack::ouster::kProfiles) {
        INFO(spec.name);
        const auto c = persontrack::daemon::parse_config("", "t.yaml",
                                                         {{"sensor.udp_profile_lidar", spec.name}});
        REQUIRE(c.sensor.udp_profile_lidar == spec.name);
        const json current{{"udp_profile_lidar", "LEGACY"}, {"udp_dest", "127.0.0.1"}};
        const json w = persontrack::daemon::wanted_sensor_config(
            c.sensor, persontrack::daemon::parse_sensor_address("127.0.0.1"), current);
        CHECK(w.value("udp_profile_lidar", "LEGACY") == spec.name);
    }
    std::string error;
    try {
        persontrack::daemon::parse_config("", "t.yaml", {{"sensor.udp_profile_lidar", "RNG99"}});
    } catch (const persontrack::daemon::ConfigError& e) {
        error = e.what();
    }
    CHECK(error.find("sensor.udp_profile_lidar: unknown value 'RNG99'") != std::string::npos);
    for (const char* name : {"FUSA_RNG15_RFL8_NIR8_DUAL", "RNG19_RFL8_SIG16_NIR16_ZONE16",
                             "RNG19_RFL8_SIG16_NIR16_RGB16_DUAL"})
        CHECK(error.find(name) != std::string::npos);
}

TEST_CASE("config/persontrack.yaml documents the sensor.configure keys with their defaults",
          "[sensor-config][config]") {
    // Proves the shipped file names every key (an unknown key would not load) at the default.
    const auto c = persontrack::daemon::load_config(
        (pt_test::source_dir() / "config" / "persontrack.yaml").string());
    const persontrack::daemon::SensorConfig d;
    CHECK(c.sensor.configure == d.configure);
    CHECK(!c.sensor.configure);
    CHECK(c.sensor.udp_dest == d.udp_dest);
    CHECK(c.sensor.lidar_mode == d.lidar_mode);
    CHECK(c.sensor.timestamp_mode == d.timestamp_mode);
    CHECK(c.sensor.udp_profile_lidar == d.udp_profile_lidar);
    CHECK(c.sensor.reinit_timeout_s == d.reinit_timeout_s);
}

TEST_CASE("udp_dest auto is this host's address on the route to the sensor", "[sensor-config]") {
    // Proves the connected-socket lookup answers the loopback address for a loopback sensor.
    using persontrack::daemon::local_address_towards;
    using persontrack::daemon::parse_sensor_address;
    CHECK(local_address_towards(parse_sensor_address("127.0.0.1:8080")) == "127.0.0.1");
    CHECK(local_address_towards(parse_sensor_address("127.0.0.5")) == "127.0.0.1");
}

TEST_CASE("persontrackd sensor.configure sets udp_dest, ports and mode, then fetches metadata",
          "[daemon][sensor-config]") {
    // Proves, for FW 2.5 and FW 3.0 answers, that the daemon POSTs exactly the keys that
    // differ (udp_dest, both ports, lidar_mode; not the unchanged timestamp mode or profile),
    // waits out INITIALIZING, and only then fetches the metadata, whose new mode it streams.
    PT_REQUIRE_SAMPLES();
    for (const auto& f : kFirmwares) {
        INFO(f.file);
        FakeSensor sensor(sample_metadata(f.file), f.fw);
        const std::string profile = sensor.config()["udp_profile_lidar"];
        const Ports p;
        const auto dir = pt_test::scratch_dir("configure-ok");
        pt_test::Child d(configure_args(sensor, p,
                                        {"--set", "sensor.lidar_mode=512x10", "--set",
                                         "sensor.timestamp_mode=TIME_FROM_INTERNAL_OSC", "--set",
                                         "sensor.udp_profile_lidar=" + profile}),
                         (dir / "d.log").string());
        const int tcp = d.wait_log_int(R"(track stream on tcp \S+ \(port (\d+)\))", 15);
        INFO(d.log());
        REQUIRE(tcp > 0);
        const auto posted = sensor.posted();
        REQUIRE(posted.size() == 1);
        CHECK(posted[0] == json{{"udp_dest", "127.0.0.1"},
                                {"udp_port_lidar", p.lidar},
                                {"udp_port_imu", p.imu},
                                {"lidar_mode", "512x10"}});
        CHECK(sensor.targets() ==
              std::vector<std::string>{"GET /api/v1/sensor/config",
                                       "POST /api/v1/sensor/config?reinit=true&persist=false",
                                       "GET /api/v1/sensor/metadata/sensor_info",
                                       "GET /api/v1/sensor/metadata/sensor_info",
                                       "GET /api/v1/sensor/metadata/sensor_info",
                                       "GET /api/v1/sensor/metadata"});
        pt_test::LineClient client(static_cast<uint16_t>(tcp));
        std::string line;
        REQUIRE(client.read_line(line));
        CHECK(json::parse(line)["lidar_mode"] == "512x10");
        CHECK(d.log().find("receiving lidar on 127.0.0.1:" + std::to_string(p.lidar)) !=
              std::string::npos);
        CHECK(d.log().find("udp_dest '10.0.0.167' -> '127.0.0.1'") != std::string::npos);
        d.signal(SIGTERM);
        CHECK(d.wait(5) == 0);

        // A second start finds the sensor as wanted: it reads, posts nothing, reinits nothing.
        const size_t before = sensor.requests().size();
        pt_test::Child again(configure_args(sensor, p, {"--set", "sensor.lidar_mode=512x10"}),
                             (dir / "d2.log").string());
        REQUIRE(again.wait_log_int(R"(track stream on tcp \S+ \(port (\d+)\))", 15) > 0);
        const auto all = sensor.targets();
        CHECK(std::vector<std::string>(all.begin() + long(before), all.end()) ==
              std::vector<std::string>{"GET /api/v1/sensor/config", "GET /api/v1/sensor/metadata"});
        CHECK(again.log().find("nothing to change") != std::string::npos);
        again.signal(SIGTERM);
        CHECK(again.wait(5) == 0);
    }
}

TEST_CASE("persontrackd sensor.configure: refusal, silence, nonsense, a sensor that stays down",
          "[daemon][sensor-config]") {
    // Proves each failure ends the daemon with one critical line naming the sensor's reply
    // (HTTP status and the body's message) and the exit code of that case: 74 when the sensor
    // refused or did not answer in time, 65 when its answer is not a sensor config.
    PT_REQUIRE_SAMPLES();
    const auto dir = pt_test::scratch_dir("configure-bad");
    const std::string log = (dir / "d.log").string();
    const Ports p;
    SECTION("refused: a mode the sensor does not have (FW 2.x 500, FW 3.x 400)") {
        for (const auto& f : kFirmwares) {
            INFO(f.file);
            FakeSensor sensor(sample_metadata(f.file), f.fw);
            pt_test::Child d(configure_args(sensor, p, {"--set", "sensor.lidar_mode=4096x5"}), log);
            CHECK(d.wait(15) == persontrack::kExitIoErr);
            const std::string err = critical_line(d.log());
            INFO(d.log());
            const std::string url =
                "http://" + sensor.host() + "/api/v1/sensor/config?reinit=true&persist=false";
            if (f.fw == Firmware::V2)
                CHECK(err == "persontrackd: [critical] sensor.configure: " + url +
                                 ": HTTP 500 Internal Server Error: Command \"set_config_param "
                                 "lidar_mode 4096x5\" failed: error: Invalid configuration value");
            else
                CHECK(err == "persontrackd: [critical] sensor.configure: " + url +
                                 ": HTTP 400 Bad Request: Invalid value '4096x5' for lidar_mode");
            CHECK(count_lines(d.log(), "[critical]") == 1);
            CHECK(sensor.config()["lidar_mode"] == "1024x10");     // nothing applied
            CHECK(sensor.targets().back().rfind("POST", 0) == 0);  // no metadata fetched after
        }
    }
    SECTION("timeout: the sensor accepts and never answers") {
        FakeSensor sensor(sample_metadata(kFirmwares[1].file), kFirmwares[1].fw);
        sensor.silent = true;
        pt_test::Child d(configure_args(sensor, p, {"--set", "sensor.http_timeout_s=1"}), log);
        CHECK(d.wait(15) == persontrack::kExitIoErr);
        CHECK(critical_line(d.log()) ==
              "persontrackd: [critical] sensor.configure: http://" + sensor.host() +
                  "/api/v1/sensor/config: no answer within 1 s (timeout)");
    }
    SECTION("timeout of the metadata fetch alone (sensor.host, no sensor.configure)") {
        // The deadline used to hold for nothing but the connect: a silent sensor hung the
        // daemon's start for ever.
        FakeSensor sensor(sample_metadata(kFirmwares[1].file), kFirmwares[1].fw);
        sensor.silent = true;
        pt_test::Child d(pt_test::loopback_daemon_args("/nonexistent/sensor.json",
                                                       {"--set", "sensor.host=" + sensor.host(),
                                                        "--set", "sensor.http_timeout_s=1"}),
                         log);
        CHECK(d.wait(15) == persontrack::kExitIoErr);
        CHECK(critical_line(d.log()) == "persontrackd: [critical] metadata: http://" +
                                            sensor.host() +
                                            "/api/v1/sensor/metadata: no answer within 1 s "
                                            "(timeout) (and no file /nonexistent/sensor.json)");
    }
    SECTION("nonsense: the config endpoint answers a web page") {
        FakeSensor sensor(sample_metadata(kFirmwares[0].file), kFirmwares[0].fw);
        sensor.garbage_config = true;
        pt_test::Child d(configure_args(sensor, p), log);
        CHECK(d.wait(15) == persontrack::kExitDataErr);
        CHECK(critical_line(d.log()) ==
              "persontrackd: [critical] sensor.configure: http://" + sensor.host() +
                  "/api/v1/sensor/config: not a sensor config (expected a JSON object): "
                  "<html><body>Ouster</body></html>");
        CHECK(sensor.posted().empty());
    }
    SECTION("the sensor stays INITIALIZING after the change") {
        FakeSensor sensor(sample_metadata(kFirmwares[1].file), kFirmwares[1].fw);
        sensor.initializing_polls = 1000000;
        pt_test::Child d(configure_args(sensor, p, {"--set", "sensor.reinit_timeout_s=2"}), log);
        CHECK(d.wait(15) == persontrack::kExitIoErr);
        CHECK(critical_line(d.log()) ==
              "persontrackd: [critical] sensor.configure: http://" + sensor.host() +
                  "/api/v1/sensor/metadata/sensor_info: not RUNNING within 2 s of "
                  "reinitialising (last: status INITIALIZING)");
    }
}

TEST_CASE("persontrackd --check-config: sensor.configure needs a host and fixed ports",
          "[daemon][sensor-config]") {
    // Proves the config check (exit 78) catches what would make configuring impossible.
    const auto dir = pt_test::scratch_dir("configure-check");
    const std::string log = (dir / "c.log").string();
    auto check = [&](std::vector<std::string> sets) {
        std::vector<std::string> a = {pt_test::persontrackd_bin(), "--check-config"};
        for (auto& s : sets) a.insert(a.end(), {"--set", s});
        pt_test::Child c(a, log);
        return c.wait(10);
    };
    CHECK(check({"sensor.configure=true"}) == persontrack::kExitConfig);
    {
        pt_test::Child c(
            {pt_test::persontrackd_bin(), "--check-config", "--set", "sensor.configure=true"}, log);
        c.wait(10);
        CHECK(c.log() ==
              "persontrackd: <defaults>: sensor.configure: needs sensor.host, the sensor to set "
              "up\n");
    }
    CHECK(check({"sensor.configure=true", "sensor.host=127.0.0.1", "sensor.lidar_port=0"}) ==
          persontrack::kExitConfig);
    CHECK(check({"sensor.lidar_mode=999x10"}) == persontrack::kExitConfig);
    CHECK(check({"sensor.udp_dest=nowhere"}) == persontrack::kExitConfig);
    CHECK(check({"sensor.configure=true", "sensor.host=127.0.0.1", "sensor.udp_dest=auto",
                 "sensor.lidar_mode=2048x10", "sensor.udp_profile_lidar=RNG15_RFL8_NIR8"}) == 0);
}

TEST_CASE("persontrack sensor-config shows the config and changes keys by hand",
          "[sensor-config]") {
    // Proves the command prints the sensor's own config (a table, or its JSON), POSTs only the
    // keys given whose value differs, waits for the sensor, and shows the config it then has.
    PT_REQUIRE_SAMPLES();
    for (const auto& f : kFirmwares) {
        INFO(f.file);
        FakeSensor sensor(sample_metadata(f.file), f.fw);
        const Run table = cli("sensor-config " + sensor.host());
        INFO(table.out << table.err);
        CHECK(table.rc == 0);
        CHECK(table.out.rfind(
                  "sensor config of http://" + sensor.host() + "/api/v1/sensor/config\n", 0) == 0);
        CHECK(table_value(table.out, "lidar_mode") == "1024x10");
        CHECK(table_value(table.out, "udp_port_lidar") == "7502");
        CHECK(table_value(table.out, "azimuth_window") == sensor.config()["azimuth_window"].dump());

        const Run as_json = cli("sensor-config " + sensor.host() + " --json");
        CHECK(as_json.rc == 0);
        CHECK(json::parse(as_json.out) == sensor.config());
        CHECK(sensor.posted().empty());

        const Run set = cli("sensor-config " + sensor.host() +
                            " --set lidar_mode=2048x10 --set udp_port_lidar=7502 --set "
                            "udp_dest=auto --json");
        INFO(set.err);
        CHECK(set.rc == 0);
        REQUIRE(sensor.posted().size() == 1);
        CHECK(sensor.posted()[0] == json{{"lidar_mode", "2048x10"}, {"udp_dest", "127.0.0.1"}});
        CHECK(json::parse(set.out)["lidar_mode"] == "2048x10");
        CHECK(set.err.find("setting lidar_mode '1024x10' -> '2048x10', udp_dest '10.0.0.167' -> "
                           "'127.0.0.1'; the sensor reinitialises\nsensor RUNNING again after") !=
              std::string::npos);

        const Run same = cli("sensor-config " + sensor.host() + " --set lidar_mode=2048x10");
        CHECK(same.rc == 0);
        CHECK(same.out.find("nothing to change") != std::string::npos);
        CHECK(sensor.posted().size() == 1);
    }
}

TEST_CASE("persontrack sensor-config: refusal, timeout, nonsense, bad --set, unreachable",
          "[sensor-config]") {
    // Proves each error is one line on stderr naming the sensor's reply, with the exit codes of
    // the daemon's same cases (74 refused/unanswered, 65 not a config, 64 a bad argument).
    PT_REQUIRE_SAMPLES();
    FakeSensor sensor(sample_metadata(kFirmwares[1].file), kFirmwares[1].fw);
    const Run refused = cli("sensor-config " + sensor.host() + " --set lidar_mode=999x10");
    CHECK(refused.rc == persontrack::kExitIoErr);
    CHECK(refused.err == "persontrack sensor-config: http://" + sensor.host() +
                             "/api/v1/sensor/config?reinit=true&persist=false: HTTP 400 Bad "
                             "Request: Invalid value '999x10' for lidar_mode\n");
    const Run unknown = cli("sensor-config " + sensor.host() + " --set lidar_mod=1024x10");
    CHECK(unknown.rc == persontrack::kExitIoErr);
    CHECK(unknown.err.find("Invalid value '1024x10' for lidar_mod") != std::string::npos);

    const Run bad_set = cli("sensor-config " + sensor.host() + " --set lidar_mode");
    CHECK(bad_set.rc == persontrack::kExitUsage);
    CHECK(bad_set.err ==
          "persontrack sensor-config: --set lidar_mode: expected key=value (e.g. "
          "lidar_mode=1024x10)\n");

    sensor.garbage_config = true;
    const Run nonsense = cli("sensor-config " + sensor.host());
    CHECK(nonsense.rc == persontrack::kExitDataErr);
    sensor.garbage_config = false;

    const Run persisted = cli("sensor-config " + sensor.host() +
                              " --set timestamp_mode=TIME_FROM_PTP_1588 --persist");
    CHECK(persisted.rc == 0);
    const auto targets = sensor.targets();
    CHECK(std::count(targets.begin(), targets.end(),
                     "POST /api/v1/sensor/config?reinit=true&persist=true") == 1);

    sensor.silent = true;
    const Run silent = cli("sensor-config " + sensor.host() + " --timeout 1");
    CHECK(silent.rc == persontrack::kExitIoErr);
    CHECK(silent.err == "persontrack sensor-config: http://" + sensor.host() +
                            "/api/v1/sensor/config: no answer within 1 s (timeout)\n");

    uint16_t closed = 0;
    {
        boost::asio::io_context io;
        boost::asio::ip::tcp::acceptor a(io, {boost::asio::ip::make_address("127.0.0.1"), 0});
        closed = a.local_endpoint().port();
    }
    const Run unreachable = cli("sensor-config 127.0.0.1:" + std::to_string(closed));
    CHECK(unreachable.rc == persontrack::kExitIoErr);
    CHECK(unreachable.err ==
          "persontrack sensor-config: http://127.0.0.1:" + std::to_string(closed) +
              "/api/v1/sensor/config: Connection refused\n");
}
