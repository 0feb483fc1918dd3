// persontrackd with output.mqtt against a real broker (Debian's mosquitto on a free loopback
// port): the retained status and the last will "offline" when the process is SIGKILLed; a
// broker that is down never stalls the sensor (TCP clients get every TRACKS, STATUS counts the
// drops) and the ERROR lines queued meanwhile arrive once it is up; a wrong password is a clear
// logged error, counted, and the daemon keeps running; an unreadable password file is exit 78.
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "daemon/line_client.h"
#include "daemon/loopback_daemon.h"
#include "daemon/sim_sender.h"
#include "persontrack/exit_codes.h"
#include "support/mqtt_broker.h"

namespace pd = persontrack::daemon;
using nlohmann::json;
using pt_test::Broker;
using pt_test::Subscriber;
using pt_test::wait_until;

namespace {

constexpr const char* kOffline = R"({"class":"STATUS","state":"offline"})";

// The last STATUS line a TCP client reads within timeout_s (null when none).
json read_status(pt_test::LineClient& c, const std::function<bool(const json&)>& until) {
    std::string line;
    while (c.read_line(line)) {
        const json j = json::parse(line);
        if (j["class"] == "STATUS" && until(j)) return j;
    }
    return json();
}

}  // namespace

TEST_CASE("persontrackd: retained status on MQTT, and the last will 'offline' on SIGKILL",
          "[daemon][mqtt]") {
    // Proves that a subscriber arriving any time learns the daemon's state from the retained
    // .../status: the latest STATUS line while it runs, "offline" once the process died without
    // a goodbye (the broker publishes the will).
    PT_REQUIRE_MOSQUITTO();
    const auto dir = pt_test::scratch_dir("mqtt-will");
    Broker broker(dir);
    REQUIRE(broker.start());
    const auto& p = pt_test::sim_packets(5);
    pt_test::Child d(
        pt_test::loopback_daemon_args(
            p.meta, {"--set", "output.mqtt.url=" + broker.url(), "--set",
                     "output.mqtt.topic_prefix=pt/will", "--set", "output.status_interval_s=0.1"}),
        (dir / "daemon.log").string());
    REQUIRE(d.wait_log("mqtt: connected to " + broker.url(), 10));
    {
        Subscriber first(broker.port(), "pt/will/#");
        REQUIRE(first.wait_count("pt/will/status", 2, 5));
        const json st = json::parse(first.on("pt/will/status").back().payload);
        CHECK(st["class"] == "STATUS");
        CHECK(st["mqtt"]["connected"] == true);
        REQUIRE(first.wait_count("pt/will/version", 1, 5));
        CHECK(json::parse(first.on("pt/will/version").front().payload)["class"] == "VERSION");
    }
    Subscriber sub(broker.port(), "pt/will/status");
    REQUIRE(sub.wait_count("pt/will/status", 1, 5));
    CHECK(sub.on("pt/will/status").front().retain);
    d.signal(SIGKILL);
    CHECK(d.wait(5) == 128 + SIGKILL);
    REQUIRE(wait_until(
        [&] {
            const auto got = sub.on("pt/will/status");
            return !got.empty() && got.back().payload == kOffline;
        },
        5));
    Subscriber late(broker.port(), "pt/will/status");  // the will is retained
    REQUIRE(late.wait_count("pt/will/status", 1, 5));
    CHECK(late.on("pt/will/status").front().payload == kOffline);
    CHECK(late.on("pt/will/status").front().retain);
}

TEST_CASE("persontrackd: a broker that is down never stalls the sensor - queued lines follow",
          "[daemon][mqtt]") {
    // Proves the receive path never waits on MQTT: with nothing listening on the broker port
    // every scan is processed and TCP clients get every TRACKS; STATUS tells mqtt.connected
    // false with the dropped tracks and failed attempts counted. The ERROR line of the silence
    // that follows (QoS 1) is held and published once a broker comes up on that port.
    PT_REQUIRE_MOSQUITTO();
    const auto dir = pt_test::scratch_dir("mqtt-down");
    Broker broker(dir);
    // The subscriber's persistent session is made first, then the broker goes away: once it is
    // back the session (and what is queued for it) is there whichever client reconnects first.
    REQUIRE(broker.start());
    Subscriber sub(broker.port(), "pt/down/#", "pt-test-down-" + std::to_string(::getpid()));
    REQUIRE(sub.wait_subscribed(5));
    broker.stop();
    const auto& p = pt_test::sim_packets(30);
    pd::Daemon d(pt_test::loopback_config(p.meta, "127.0.0.1",
                                          {{"output.mqtt.url", broker.url()},
                                           {"output.mqtt.topic_prefix", "pt/down"},
                                           {"output.mqtt.reconnect_max_s", "0.2"},
                                           {"output.status_interval_s", "0.1"},
                                           {"sensor.no_data_timeout_s", "0.5"}}),
                 pt_test::in_process());
    d.start();
    pt_test::LineClient tcp(d.tcp_port());
    REQUIRE(tcp.connected());
    REQUIRE(pt_test::send_packets(p, "127.0.0.1", d.lidar_port(), d.imu_port()) ==
            p.datagrams.size());
    std::string line;
    int last_frame = -1, tracks_lines = 0;
    while (last_frame < 29 && tcp.read_line(line)) {
        const json j = json::parse(line);
        if (j["class"] != "TRACKS") continue;
        last_frame = j["frame_id"];
        ++tracks_lines;
    }
    CHECK(last_frame == 29);
    const json st = read_status(
        tcp, [&](const json& j) { return j["frames_processed"].get<int>() == tracks_lines; });
    REQUIRE(st.is_object());
    CHECK(st["mqtt"]["connected"] == false);
    CHECK(st["mqtt"]["dropped"].get<int>() >= tracks_lines);  // every TRACKS, QoS 0
    CHECK(st["mqtt"]["connect_errors"].get<int>() >= 1);
    CHECK(st["mqtt"]["connects"] == 0);
    // The silence's ERROR is queued (QoS 1) while there is no broker...
    const json queued = read_status(tcp, [](const json& j) { return j["mqtt"]["queued"] >= 1; });
    REQUIRE(queued.is_object());
    // ...and published once one listens.
    REQUIRE(broker.start());
    REQUIRE(sub.wait_count("pt/down/errors", 1, 10));
    CHECK(json::parse(sub.on("pt/down/errors").front().payload)["message"].get<std::string>().rfind(
              "no data from the sensor", 0) == 0);
    d.stop();
}

TEST_CASE("persontrackd: a wrong MQTT password is logged, counted, and the daemon runs on",
          "[daemon][mqtt]") {
    // Proves a refused login is a clear error line (not a crash, not silence) and STATUS counts
    // the attempts while TRACKS still flow to TCP clients; a password file that cannot be read
    // stops the start with exit 78 naming the key.
    PT_REQUIRE_MOSQUITTO();
    const auto dir = pt_test::scratch_dir("mqtt-daemon-auth");
    const std::string pw = (dir / "passwd").string();
    REQUIRE(std::system(
                ("mosquitto_passwd -b -c " + pw + " sensor right >/dev/null 2>&1").c_str()) == 0);
    Broker broker(dir, "allow_anonymous false\npassword_file " + pw + "\n");
    REQUIRE(broker.start());
    const std::string secret = (dir / "secret").string();
    std::ofstream(secret) << "Wr0ngPa55\n";
    const auto& p = pt_test::sim_packets(5);
    pt_test::Child d(
        pt_test::loopback_daemon_args(
            p.meta,
            {"--set", "output.mqtt.url=" + broker.url(), "--set", "output.mqtt.username=sensor",
             "--set", "output.mqtt.password_file=" + secret, "--set",
             "output.mqtt.reconnect_max_s=0.2", "--set", "output.status_interval_s=0.1"}),
        (dir / "daemon.log").string());
    const auto ports = pt_test::wait_ports(d, 10);
    REQUIRE(ports.tcp > 0);
    REQUIRE(d.wait_log("connection refused: Connection Refused: not authorised.", 10));
    CHECK(d.log().find("Wr0ngPa55") == std::string::npos);  // the password is never logged
    pt_test::LineClient tcp(static_cast<uint16_t>(ports.tcp));
    REQUIRE(pt_test::send_packets(p, "127.0.0.1", static_cast<uint16_t>(ports.lidar),
                                  static_cast<uint16_t>(ports.imu)) == p.datagrams.size());
    const json st = read_status(tcp, [](const json& j) {
        return j["frames_processed"].get<int>() >= 1 && j["mqtt"]["connect_errors"] >= 2;
    });
    REQUIRE(st.is_object());
    CHECK(st["mqtt"]["connect_errors"].get<int>() >= 2);
    CHECK(st["mqtt"]["connected"] == false);
    CHECK(d.running());
    d.signal(SIGTERM);
    CHECK(d.wait(10) == 0);

    const std::string log = (dir / "missing.log").string();
    CHECK(pt_test::run_child(pt_test::loopback_daemon_args(
                                 p.meta, {"--set", "output.mqtt.url=" + broker.url(), "--set",
                                          "output.mqtt.password_file=" + (dir / "nope").string()}),
                             log, 10) == persontrack::kExitConfig);
    std::ifstream in(log);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    CHECK(text.find("output.mqtt.password_file: cannot read") != std::string::npos);
}

TEST_CASE("output.mqtt keys: defaults as shipped, bad values named", "[config][mqtt]") {
    // Proves the shipped config/persontrack.yaml's mqtt block is the struct's defaults and that a
    // bad URL or topic prefix is a one-line error at its key (exit 78 at start).
    const auto shipped =
        pd::load_config((pt_test::source_dir() / "config" / "persontrack.yaml").string());
    const auto d = pd::parse_config("", "x");
    CHECK(shipped.output.mqtt.url == "");
    CHECK(shipped.output.mqtt.queue_messages == d.output.mqtt.queue_messages);
    CHECK(shipped.output.mqtt.keepalive_s == d.output.mqtt.keepalive_s);
    CHECK(shipped.output.mqtt.reconnect_min_s == d.output.mqtt.reconnect_min_s);
    CHECK(shipped.output.mqtt.reconnect_max_s == d.output.mqtt.reconnect_max_s);
    const auto c =
        pd::parse_config("output:\n  mqtt: {url: \"mqtts://10.1.2.3\", username: u}\n", "t.yaml");
    CHECK(c.output.mqtt.url == "mqtts://10.1.2.3");
    CHECK(c.output.mqtt.username == "u");
    auto error_of = [](const std::string& yaml) {
        try {
            pd::parse_config(yaml, "t.yaml");
        } catch (const pd::ConfigError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    CHECK(error_of("output:\n  mqtt:\n    url: \"tcp://h:1883\"\n") ==
          "t.yaml:3:10: output.mqtt.url: expected mqtt://HOST[:PORT] or mqtts://HOST[:PORT], got "
          "'tcp://h:1883'");
    CHECK(error_of("output:\n  mqtt:\n    topic_prefix: \"a/#\"\n")
              .find("output.mqtt.topic_prefix: a topic prefix has no wildcard") !=
          std::string::npos);
    CHECK(error_of("output:\n  mqtt:\n    queue_messages: 0\n")
              .find("output.mqtt.queue_messages: must be between 1 and 1000000") !=
          std::string::npos);
}

TEST_CASE("persontrackd SIGHUP with a new MQTT topic prefix: goodbye on the old, status on the new",
          "[daemon][mqtt][reload]") {
    // Proves output.mqtt is reloaded: the old connection ends cleanly ("offline" retained on
    // the old prefix, published by the daemon itself) and STATUS lines go to the new prefix.
    PT_REQUIRE_MOSQUITTO();
    const auto dir = pt_test::scratch_dir("mqtt-reload");
    Broker broker(dir);
    REQUIRE(broker.start());
    const std::string cfg = (dir / "persontrack.yaml").string();
    auto write_config = [&](const std::string& prefix) {
        std::ofstream(cfg) << "output:\n  status_interval_s: 0.1\n  mqtt:\n    url: \""
                           << broker.url() << "\"\n    topic_prefix: " << prefix << "\n";
    };
    write_config("pt/old");
    Subscriber sub(broker.port(), "pt/#");
    REQUIRE(sub.wait_subscribed(5));
    const auto& p = pt_test::sim_packets(5);
    auto args = pt_test::loopback_daemon_args(p.meta, {"--config", cfg});
    pt_test::Child d(args, (dir / "daemon.log").string());
    REQUIRE(sub.wait_count("pt/old/status", 1, 10));
    write_config("pt/new");
    d.signal(SIGHUP);
    REQUIRE(d.wait_log("reloaded " + cfg, 5));
    REQUIRE(sub.wait_count("pt/new/status", 1, 5));
    CHECK(json::parse(sub.on("pt/new/status").back().payload)["class"] == "STATUS");
    CHECK(sub.on("pt/old/status").back().payload == kOffline);
    CHECK(d.running());
    d.signal(SIGTERM);
    CHECK(d.wait(10) == 0);
    // A clean stop says goodbye too.
    REQUIRE(wait_until([&] { return sub.on("pt/new/status").back().payload == kOffline; }, 5));
}
