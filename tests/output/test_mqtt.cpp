// MqttSink against a real broker (Debian's mosquitto on a free loopback port, its own config in
// a scratch folder): topics and payloads by line class, QoS 1 kept across a broker restart,
// the queue bound, TLS with a CA made here, a refused login, and a stopped broker.
#include <catch2/catch.hpp>

#include "persontrack/output/mqtt_sink.h"
#include "support/mqtt_broker.h"
#include "support/paths.h"

using persontrack::output::MqttSink;
using persontrack::output::MqttSinkOptions;
using persontrack::output::MqttTopic;
using persontrack::output::MqttUrl;
using persontrack::output::parse_mqtt_url;
using pt_test::Broker;
using pt_test::Subscriber;
using pt_test::wait_until;

namespace {

MqttSinkOptions options_for(int port, const std::string& prefix) {
    MqttSinkOptions o;
    o.broker.host = "127.0.0.1";
    o.broker.port = port;
    o.client_id = "pt-test-sink-" + std::to_string(::getpid()) + "-" + prefix;
    o.topic_prefix = "persontrack/" + prefix;
    o.reconnect_min_s = 0.05;
    o.reconnect_max_s = 0.2;
    return o;
}

std::string line(const std::string& cls, int n) {
    return R"({"class":")" + cls + R"(","n":)" + std::to_string(n) + "}";
}

bool connected(MqttSink& s, double timeout_s = 5.0) {
    return wait_until([&] { return s.counters().connected; }, timeout_s);
}

std::string events_text(MqttSink& s) {
    std::string all;
    for (const auto& e : s.take_events()) all += e.text + "\n";
    return all;
}

}  // namespace

TEST_CASE("mqtt URLs: scheme, host, port", "[mqtt]") {
    MqttUrl u;
    REQUIRE(parse_mqtt_url("mqtt://broker.example:1884", u));
    CHECK((u.host == "broker.example" && u.port == 1884 && !u.tls));
    REQUIRE(parse_mqtt_url("mqtts://10.0.0.2", u));
    CHECK((u.host == "10.0.0.2" && u.port == 8883 && u.tls));
    REQUIRE(parse_mqtt_url("mqtt://[::1]:1883", u));
    CHECK((u.host == "::1" && u.port == 1883));
    CHECK(parse_mqtt_url("mqtt://h", u));
    CHECK(u.port == 1883);
    CHECK_FALSE(parse_mqtt_url("http://h:1883", u));
    CHECK_FALSE(parse_mqtt_url("mqtt://:1883", u));
    CHECK_FALSE(parse_mqtt_url("mqtt://h:99999", u));
    CHECK_FALSE(parse_mqtt_url("mqtt://h:x", u));
    CHECK_FALSE(parse_mqtt_url("mqtt://user@h", u));
}

TEST_CASE("each line class goes to its topic with the same JSON - status and version retained",
          "[mqtt]") {
    // Proves the topic table: TRACKS -> tracks (QoS 0), ZONE -> zones, COUNTS -> counts,
    // ERROR -> errors (QoS 1), STATUS -> status and VERSION -> version (retained), payloads
    // byte-identical to the stream lines.
    PT_REQUIRE_MOSQUITTO();
    const auto dir = pt_test::scratch_dir("mqtt-topics");
    Broker broker(dir);
    REQUIRE(broker.start());
    Subscriber sub(broker.port(), "persontrack/SN1/#");
    REQUIRE(sub.wait_subscribed(5));
    MqttSink sink(options_for(broker.port(), "SN1"));
    REQUIRE(connected(sink));
    const std::vector<std::pair<std::string, std::string>> sent = {
        {"TRACKS", "tracks"}, {"ZONE", "zones"},    {"COUNTS", "counts"},
        {"ERROR", "errors"},  {"STATUS", "status"}, {"VERSION", "version"}};
    for (const auto& [cls, topic] : sent) sink.publish_line(line(cls, 1));
    sink.publish_line(R"({"class":"UNKNOWN","n":1})");  // no topic: ignored
    for (const auto& [cls, topic] : sent) {
        INFO(topic);
        REQUIRE(sub.wait_count("persontrack/SN1/" + topic, 1, 5));
        const auto r = sub.on("persontrack/SN1/" + topic).front();
        CHECK(r.payload == line(cls, 1));
        CHECK(r.qos == (cls == "TRACKS" || cls == "STATUS" ? 0 : 1));
        CHECK_FALSE(r.retain);  // live delivery
    }
    // A subscriber arriving later gets the retained status and version only.
    Subscriber late(broker.port(), "persontrack/SN1/#");
    REQUIRE(late.wait_count("persontrack/SN1/version", 1, 5));
    REQUIRE(late.wait_count("persontrack/SN1/status", 1, 5));
    CHECK(late.on("persontrack/SN1/status").front().retain);
    CHECK(late.on("persontrack/SN1/status").front().payload == line("STATUS", 1));
    CHECK(late.on("persontrack/SN1/tracks").empty());
    CHECK(sub.got().size() == sent.size());
    const auto c = sink.counters();
    CHECK(c.dropped == 0);
    CHECK(c.queued == 0);
    CHECK(c.connects == 1);
}

TEST_CASE("QoS 1 lines published while the broker restarts all arrive afterwards, in order",
          "[mqtt]") {
    // Proves the bounded QoS 1 queue: zone events, counts and errors published while the broker
    // is down are held and resent once it is back; TRACKS meanwhile are dropped and counted.
    // (The stopping broker also hands the subscriber the sink's will "offline" on .../status.)
    PT_REQUIRE_MOSQUITTO();
    const auto dir = pt_test::scratch_dir("mqtt-restart");
    Broker broker(dir);
    REQUIRE(broker.start());
    // A persistent session: the broker keeps its subscription and queue across the restart.
    Subscriber sub(broker.port(), "persontrack/SN2/#", "pt-test-sub-" + std::to_string(getpid()));
    REQUIRE(sub.wait_subscribed(5));
    MqttSink sink(options_for(broker.port(), "SN2"));
    REQUIRE(connected(sink));
    sink.publish_line(line("COUNTS", 0));
    REQUIRE(sub.wait_count("persontrack/SN2/counts", 1, 5));

    broker.stop();
    REQUIRE(wait_until([&] { return !sink.counters().connected; }, 5));
    for (int i = 1; i <= 20; ++i) {
        sink.publish_line(line(i % 2 ? "COUNTS" : "ZONE", i));
        sink.publish_line(line("TRACKS", i));
    }
    CHECK(sink.counters().queued == 20);
    CHECK(sink.counters().dropped == 20);  // the tracks
    REQUIRE(broker.start());
    REQUIRE(sub.wait_count("persontrack/SN2/counts", 11, 10));
    REQUIRE(sub.wait_count("persontrack/SN2/zones", 10, 5));
    std::vector<std::string> got;
    for (const auto& r : sub.got())
        if (r.topic == "persontrack/SN2/counts" || r.topic == "persontrack/SN2/zones")
            got.push_back(r.payload);
    std::vector<std::string> want{line("COUNTS", 0)};
    for (int i = 1; i <= 20; ++i) want.push_back(line(i % 2 ? "COUNTS" : "ZONE", i));
    CHECK(got == want);
    CHECK(wait_until([&] { return sink.counters().queued == 0; }, 5));
    CHECK(sink.counters().connects == 2);
    // (Whether a failed attempt logs "N QoS 1 messages kept" depends on when the broker is back
    // within the backoff, so it is not asserted here.)
}

TEST_CASE("the QoS 1 queue is bounded: past queue_messages lines are dropped and counted",
          "[mqtt]") {
    // Proves a broker away for long costs bounded memory: the first queue_messages are kept.
    PT_REQUIRE_MOSQUITTO();
    const auto dir = pt_test::scratch_dir("mqtt-bound");
    Broker broker(dir);
    auto o = options_for(broker.port(), "SN3");
    o.queue_messages = 5;
    MqttSink sink(o);  // the broker is not up yet: nothing to connect to
    for (int i = 0; i < 12; ++i) sink.publish_line(line("ZONE", i));
    CHECK(sink.counters().queued == 5);
    CHECK(sink.counters().dropped == 7);
    CHECK(wait_until([&] { return sink.counters().connect_errors >= 2; }, 5));  // retrying
    REQUIRE(broker.start());
    Subscriber sub(broker.port(), "persontrack/SN3/#");
    REQUIRE(sub.wait_subscribed(5));
    // The sink may connect before the subscriber; what it held is published once connected.
    REQUIRE(connected(sink));
    REQUIRE(wait_until([&] { return sink.counters().queued == 0; }, 5));
    CHECK(sink.counters().published == 5);
}

TEST_CASE("a broker that stops reading never blocks publish - tracks are dropped, counted",
          "[mqtt]") {
    // Proves the caller's side never waits on the network: a SIGSTOPped broker (socket full)
    // and then no broker at all; every publish returns and the drops are counted.
    PT_REQUIRE_MOSQUITTO();
    const auto dir = pt_test::scratch_dir("mqtt-slow");
    Broker broker(dir);
    REQUIRE(broker.start());
    MqttSink sink(options_for(broker.port(), "SN4"));
    REQUIRE(connected(sink));
    broker.pause();
    const std::string big = R"({"class":"TRACKS","pad":")" + std::string(60000, 'x') + "\"}";
    for (int i = 0; i < 400; ++i) {  // 24 MB: more than the socket buffers hold
        sink.publish_line(big);
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    CHECK(wait_until([&] { return sink.counters().dropped > 0; }, 5));
    broker.resume();
    broker.stop();
    REQUIRE(wait_until([&] { return !sink.counters().connected; }, 5));
    const uint64_t before = sink.counters().dropped;
    for (int i = 0; i < 100; ++i) sink.publish_line(line("TRACKS", i));
    CHECK(sink.counters().dropped == before + 100);
}

TEST_CASE("mqtts: TLS with a CA made here - a wrong CA is refused and counted", "[mqtt]") {
    // Proves the TLS path: the broker's certificate (for 127.0.0.1) is checked against
    // ca_file; lines arrive over TLS; another CA fails the handshake, is retried and counted.
    PT_REQUIRE_MOSQUITTO();
    if (std::system("command -v openssl >/dev/null") != 0) PT_SKIP("openssl is not installed");
    const auto dir = pt_test::scratch_dir("mqtt-tls");
    const std::string d = dir.string();
    const std::string mk =
        "cd " + d +
        " && openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -days 2 "
        "-subj /CN=pt-test-ca"
        " -keyout ca.key -out ca.crt"
        " && openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -days 2 "
        "-subj /CN=other-ca"
        " -keyout other.key -out other.crt"
        " && openssl req -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -subj "
        "/CN=127.0.0.1 -keyout server.key"
        " -out server.csr"
        " && printf 'subjectAltName=IP:127.0.0.1\\n' > san.ext"
        " && openssl x509 -req -in server.csr -CA ca.crt -CAkey ca.key -CAcreateserial -days 2"
        " -extfile san.ext -out server.crt";
    REQUIRE(std::system(("(" + mk + ") >" + d + "/openssl.log 2>&1").c_str()) == 0);
    const int tls_port = pt_test::free_tcp_port();
    Broker broker(dir, "listener " + std::to_string(tls_port) + " 127.0.0.1\ncafile " + d +
                           "/ca.crt\ncertfile " + d + "/server.crt\nkeyfile " + d +
                           "/server.key\nallow_anonymous true\n");
    REQUIRE(broker.start(tls_port));
    Subscriber sub(broker.port(), "persontrack/SN5/#");  // on the plain listener
    REQUIRE(sub.wait_subscribed(5));
    auto o = options_for(tls_port, "SN5");
    o.broker.tls = true;
    o.ca_file = d + "/ca.crt";
    MqttSink sink(o);
    REQUIRE(connected(sink));
    sink.publish_line(line("ZONE", 7));
    REQUIRE(sub.wait_count("persontrack/SN5/zones", 1, 5));
    CHECK(sub.on("persontrack/SN5/zones").front().payload == line("ZONE", 7));

    auto wrong = options_for(tls_port, "SN5-wrong");
    wrong.broker.tls = true;
    wrong.ca_file = d + "/other.crt";
    MqttSink bad(wrong);
    CHECK(wait_until([&] { return bad.counters().connect_errors >= 2; }, 5));
    CHECK_FALSE(bad.counters().connected);
    CHECK(bad.counters().connects == 0);
}

TEST_CASE("a wrong password is refused with a clear event, counted, and retried", "[mqtt]") {
    // Proves authentication: mosquitto_passwd's file; the right password connects, a wrong one
    // gives "not authorised" in the events, connect_errors grows and the sink keeps trying.
    PT_REQUIRE_MOSQUITTO();
    const auto dir = pt_test::scratch_dir("mqtt-auth");
    const std::string pw = (dir / "passwd").string();
    REQUIRE(std::system(
                ("mosquitto_passwd -b -c " + pw + " sensor s3cret >/dev/null 2>&1").c_str()) == 0);
    Broker broker(dir, "allow_anonymous false\npassword_file " + pw + "\n");
    REQUIRE(broker.start());
    auto good = options_for(broker.port(), "SN6");
    good.username = "sensor";
    good.password = "s3cret";
    MqttSink ok(good);
    REQUIRE(connected(ok));

    auto o = options_for(broker.port(), "SN6-bad");
    o.username = "sensor";
    o.password = "wrong";
    MqttSink sink(o);
    REQUIRE(wait_until([&] { return sink.counters().connect_errors >= 2; }, 5));
    CHECK_FALSE(sink.counters().connected);
    const std::string ev = events_text(sink);
    INFO(ev);
    CHECK(ev.find("connection refused: Connection Refused: not authorised.") != std::string::npos);
    sink.publish_line(line("COUNTS", 1));  // still accepted into the queue
    CHECK(sink.counters().queued == 1);
}
