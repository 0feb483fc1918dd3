// The rough edges a new user hits with persontrackd (issue 20, "bad input a user gives"): a
// second daemon on a held UDP port, a silent sensor, VERSION lines on UDP and in the file,
// --check-config and metadata, what the log levels print, SIGHUP with restart-only keys.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/time.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "daemon/line_client.h"
#include "daemon/loopback_daemon.h"
#include "daemon/process.h"
#include "daemon/sim_sender.h"
#include "persontrack/sim/scenario.h"
#include "support/udp_listener.h"

namespace pd = persontrack::daemon;
using nlohmann::json;

namespace {

// The datagrams of frames [from, to) of a simulated capture (IMU packets go with the frame
// whose lidar packets surround them).
pt_test::SimPackets frames_of(const pt_test::SimPackets& p, int from, int to) {
    pt_test::SimPackets part = p;
    part.datagrams.clear();
    part.lidar = part.imu = 0;
    part.frames = to - from;
    uint64_t lidar = 0;
    for (const auto& d : p.datagrams) {
        const bool is_lidar = d.payload.size() == p.lidar_size;
        const int frame = static_cast<int>(lidar / p.lidar_per_frame);
        if (is_lidar) ++lidar;
        if (frame < from || frame >= to) continue;
        part.datagrams.push_back(d);
        ++(is_lidar ? part.lidar : part.imu);
    }
    return part;
}

// Reads lines until one of class `cls` (whose message contains `text`, if given) arrives;
// every line read is kept in `seen`. False on timeout.
bool read_until_class(pt_test::LineClient& c, const std::string& cls, json& out,
                      std::vector<json>& seen, const std::string& text = "") {
    std::string line;
    while (c.read_line(line)) {
        const json j = json::parse(line);
        seen.push_back(j);
        if (j["class"] == cls &&
            (text.empty() || j.value("message", "").find(text) != std::string::npos)) {
            out = j;
            return true;
        }
    }
    return false;
}

std::string class_of(const std::string& line) { return json::parse(line)["class"]; }

std::string first_line(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    return line;
}

}  // namespace

TEST_CASE("persontrackd: a UDP port another daemon holds stops the start with exit 74",
          "[daemon][input]") {
    // Proves a second daemon can no longer bind the first one's lidar (or IMU) port and share
    // or steal its packets: start() fails with kExitIoErr naming the port; with
    // sensor.reuse_port: true both may bind (the user asked for sharing).
    const auto& p = pt_test::sim_packets(2);
    pd::Daemon first(pt_test::loopback_config(p.meta, "127.0.0.1"), pt_test::in_process());
    first.start();
    const std::string lidar = std::to_string(first.lidar_port());
    const std::string imu = std::to_string(first.imu_port());
    REQUIRE(first.lidar_port() > 0);

    SECTION("lidar port") {
        pd::Daemon second(
            pt_test::loopback_config(p.meta, "127.0.0.1", {{"sensor.lidar_port", lidar}}),
            pt_test::in_process());
        try {
            second.start();
            FAIL("the second daemon started on the lidar port " << lidar);
        } catch (const pd::DaemonError& e) {
            CHECK(e.exit_code == 74);
            CHECK(std::string(e.what()) ==
                  "udp 127.0.0.1:" + lidar + ": port " + lidar +
                      " is already in use by another socket (another persontrackd? set "
                      "sensor.reuse_port: true to share it)");
        }
    }
    SECTION("IMU port, on the dual-stack bind") {
        pd::Daemon second(pt_test::loopback_config(p.meta, "\"::\"", {{"sensor.imu_port", imu}}),
                          pt_test::in_process());
        try {
            second.start();
            FAIL("the second daemon started on the IMU port " << imu);
        } catch (const pd::DaemonError& e) {
            CHECK(e.exit_code == 74);
            CHECK(std::string(e.what()).find("port " + imu + " is already in use") !=
                  std::string::npos);
        }
    }
    SECTION("sharing asked for on both") {
        // Only sockets that all ask for sharing share: the first daemon did not.
        pd::Daemon a(pt_test::loopback_config(p.meta, "127.0.0.1", {{"sensor.reuse_port", "true"}}),
                     pt_test::in_process());
        a.start();
        pd::Daemon b(
            pt_test::loopback_config(p.meta, "127.0.0.1",
                                     {{"sensor.reuse_port", "true"},
                                      {"sensor.lidar_port", std::to_string(a.lidar_port())}}),
            pt_test::in_process());
        CHECK_NOTHROW(b.start());
        CHECK(b.lidar_port() == a.lidar_port());
    }
}

TEST_CASE("persontrackd: a silent sensor is told to every client, in STATUS, and ends the tracks",
          "[daemon][silence]") {
    // Proves the silent-sensor rules: a client connecting during a silence gets VERSION then the
    // ERROR line; STATUS says how long ago the last packet came (last_packet_age_s) and reports
    // no tracks; when data is back the tracks start afresh (no track continues from before the
    // silence) and new clients get no stale ERROR.
    const auto& all = pt_test::sim_packets(60);
    REQUIRE(frames_of(all, 0, 30).lidar == 30 * all.lidar_per_frame);
    pd::Daemon d(pt_test::loopback_config(
                     all.meta, "127.0.0.1",
                     {{"sensor.no_data_timeout_s", "1.5"}, {"output.status_interval_s", "0.1"}}),
                 pt_test::in_process());
    d.start();
    std::this_thread::sleep_for(std::chrono::milliseconds(1800));  // silent from the start

    pt_test::LineClient early(d.tcp_port());
    REQUIRE(early.connected());
    std::string line;
    REQUIRE(early.read_line(line));
    CHECK(class_of(line) == "VERSION");
    REQUIRE(early.read_line(line));
    const json first_error = json::parse(line);
    CHECK(first_error["class"] == "ERROR");
    CHECK(first_error["message"].get<std::string>().rfind("no data from the sensor for ", 0) == 0);
    json status;
    std::vector<json> seen;
    REQUIRE(read_until_class(early, "STATUS", status, seen));
    CHECK(status["last_packet_age_s"].get<double>() >= 1.5);

    // Data: the walker is tracked. Frame k+1 is sent once frame k-1's TRACKS came, so a slow
    // (sanitizer) build skips no scan (newest wins would) and the walker is confirmed by 29.
    auto feed = [&](int from, int to, std::vector<json>& got) {
        json t;
        for (int k = from; k < to; ++k) {
            const auto frame = frames_of(all, k, k + 1);
            REQUIRE(pt_test::send_packets(frame, "127.0.0.1", d.lidar_port(), d.imu_port()) ==
                    frame.datagrams.size());
            while (k > from && (got.empty() || got.back()["frame_id"] < k - 1)) {
                REQUIRE(read_until_class(early, "TRACKS", t, seen));
                got.push_back(t);
            }
        }
        while (got.empty() || got.back()["frame_id"] < to - 1) {
            REQUIRE(read_until_class(early, "TRACKS", t, seen));
            got.push_back(t);
        }
    };
    seen.clear();
    std::vector<json> got;
    feed(0, 30, got);
    json tracks = got.back();
    REQUIRE(tracks["frame_id"] == 29);
    REQUIRE(tracks["tracks"].size() == 1);  // someone is claimed there before the silence
    // Its age is not asserted: under load (sanitizers, 2 cores) a starved input thread loses
    // datagrams and the track may be young; what this test proves comes after the silence.
    const int id_before = tracks["tracks"][0]["id"];

    // Silence: one ERROR, then STATUS without tracks.
    json error;
    seen.clear();
    REQUIRE(read_until_class(early, "ERROR", error, seen, "no data from the sensor"));
    REQUIRE(read_until_class(early, "STATUS", status, seen));
    CHECK(status["tracks"] == 0);
    CHECK(status["last_packet_age_s"].get<double>() >= 1.5);
    pt_test::LineClient during(d.tcp_port());
    REQUIRE(during.read_line(line));
    CHECK(class_of(line) == "VERSION");
    REQUIRE(during.read_line(line));
    CHECK(json::parse(line)["message"].get<std::string>().rfind("no data from the sensor", 0) == 0);

    // Data again, frame ids running on: the old track does not continue.
    seen.clear();
    got.clear();
    feed(30, 60, got);
    CHECK(got.front()["frame_id"] >= 30);
    CHECK(got.front()["tracks"].empty());  // the background is being rebuilt from this scan
    for (const auto& f : got) {
        const int since = f["frame_id"].get<int>() - 30;
        for (const auto& t : f["tracks"]) CHECK(t["age"].get<int>() <= since);
    }
    tracks = got.back();
    REQUIRE(tracks["frame_id"] == 59);
    REQUIRE(tracks["tracks"].size() == 1);  // and the walker is tracked again, as a new track
    CHECK(tracks["tracks"][0]["id"].get<int>() != id_before);
    REQUIRE(read_until_class(early, "STATUS", status, seen));
    CHECK(status["last_packet_age_s"].get<double>() < 1.5);
    pt_test::LineClient later(d.tcp_port());
    REQUIRE(later.read_line(line));
    CHECK(class_of(line) == "VERSION");
    REQUIRE(later.read_line(line));
    CHECK(class_of(line) != "ERROR");  // the condition ended with the silence
}

TEST_CASE("persontrackd: UDP destinations get VERSION at start and every version_interval_s",
          "[daemon][udp]") {
    // Proves UDP listeners learn proto_major without a TCP greeting: the first datagram is
    // VERSION, and it comes again about every output.udp.version_interval_s; 0 sends it once.
    const auto& p = pt_test::sim_packets(2);
    pt_test::UdpListener rx(0.2);
    const std::string dest = "[\"127.0.0.1:" + std::to_string(rx.port) + "\"]";
    std::string interval;
    size_t at_least = 0, at_most = 0;
    SECTION("every 0.3 s") {
        interval = "0.3";
        at_least = 3;
        at_most = 6;
    }
    SECTION("0: once") {
        interval = "0";
        at_least = at_most = 1;
    }
    pd::Daemon d(pt_test::loopback_config(p.meta, "127.0.0.1",
                                          {{"output.udp.destinations", dest},
                                           {"output.udp.version_interval_s", interval}}),
                 pt_test::in_process());
    d.start();
    const auto got = rx.collect(1.4);
    REQUIRE_FALSE(got.empty());
    CHECK(class_of(got.front()) == "VERSION");
    size_t versions = 0;
    for (const auto& g : got)
        if (class_of(g) == "VERSION") {
            ++versions;
            CHECK(json::parse(g)["proto_major"] == 1);
        }
    CHECK(versions >= at_least);
    CHECK(versions <= at_most);
}

TEST_CASE("persontrackd: every JSONL file starts with a VERSION line, also after rotation",
          "[daemon][file]") {
    // Proves a reader of output.file.path (or of any rotated PATH.N) learns proto_major from
    // its first line: the daemon writes VERSION first in each file it opens.
    const auto& p = pt_test::sim_packets(2);
    const auto dir = pt_test::scratch_dir("file-version");
    const std::string path = (dir / "tracks.jsonl").string();
    for (const auto& s : {path, path + ".1", path + ".2"}) std::filesystem::remove(s);
    {
        pd::Daemon d(pt_test::loopback_config(p.meta, "127.0.0.1",
                                              {{"output.file.path", path},
                                               {"output.file.max_bytes", "3000"},
                                               {"output.file.keep", "2"},
                                               {"output.status_interval_s", "0.05"}}),
                     pt_test::in_process());
        d.start();
        std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // STATUS lines pile up
    }
    for (const auto& s : {path, path + ".1", path + ".2"}) {
        INFO(s);
        REQUIRE(std::filesystem::exists(s));
        CHECK(class_of(first_line(s)) == "VERSION");
    }
}

namespace {

// A short simulated capture (demo scenario) with its metadata beside it, made once per run.
struct Capture {
    std::string pcap, meta;
};
const Capture& small_capture() {
    static const Capture c = [] {
        const auto dir = pt_test::scratch_dir("edges-capture");
        Capture k{(dir / "walk.pcap").string(), (dir / "walk.json").string()};
        persontrack::sim::Simulator sim(
            persontrack::sim::load_scenario(
                (pt_test::source_dir() / "tools" / "scenarios" / "demo-512x10.yaml").string()),
            1);
        persontrack::sim::write_simulation(sim, k.pcap, "", k.meta, 12);
        return k;
    }();
    return c;
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
}

size_t count_lines(const std::string& text, const std::regex& re) {
    size_t n = 0;
    for (const auto& l : lines_of(text)) n += std::regex_search(l, re);
    return n;
}

}  // namespace

TEST_CASE("persontrackd --check-config loads the metadata as the start does", "[config][e2e]") {
    // Proves --check-config no longer says ok for metadata the daemon then refuses: the same
    // one-line message naming the file and the same exit code (65) as the start; and that a
    // directory given as --config is refused like an unreadable file (78).
    const auto dir = pt_test::scratch_dir("check-config");
    const std::string bad = (dir / "notmeta.json").string(), log = (dir / "out.log").string();
    std::ofstream(bad) << R"({"foo":1})";
    const std::string expected =
        "metadata: " + bad + ": metadata field 'beam_altitude_angles' is missing";

    CHECK(pt_test::run_child(
              {pt_test::persontrackd_bin(), "--set", "sensor.metadata=" + bad, "--check-config"},
              log, 10) == 65);
    pt_test::Child check(
        {pt_test::persontrackd_bin(), "--set", "sensor.metadata=" + bad, "--check-config"}, log);
    REQUIRE(check.wait(10) == 65);
    CHECK(lines_of(check.log()) == std::vector<std::string>{"persontrackd: " + expected});

    pt_test::Child start(pt_test::loopback_daemon_args(bad), (dir / "start.log").string());
    CHECK(start.wait(10) == 65);
    CHECK(start.log().find("[critical] " + expected) != std::string::npos);

    // A replay checks the capture's own X.json.
    const std::string pcap = (dir / "x.pcap").string();
    std::filesystem::copy_file(small_capture().pcap, pcap,
                               std::filesystem::copy_options::overwrite_existing);
    std::ofstream(dir / "x.json") << R"({"foo":1})";
    CHECK(pt_test::run_child({pt_test::persontrackd_bin(), "--replay", pcap, "--check-config"}, log,
                             10) == 65);

    // Good metadata: ok, and what it describes.
    pt_test::Child good({pt_test::persontrackd_bin(), "--set",
                         "sensor.metadata=" + small_capture().meta, "--check-config"},
                        log);
    REQUIRE(good.wait(10) == 0);
    CHECK(good.log() == "<defaults>: ok (" + small_capture().meta + ": OS-1-32-G 512x10 LEGACY)\n");

    // A directory, and a missing file, as --config: exit 78 with the path named.
    const std::string folder = dir.string();
    pt_test::Child d({pt_test::persontrackd_bin(), "--config", folder, "--check-config"}, log);
    REQUIRE(d.wait(10) == 78);
    CHECK(lines_of(d.log()) == std::vector<std::string>{"persontrackd: " + folder +
                                                        ": is a directory, not a config file"});
    pt_test::Child m({pt_test::persontrackd_bin(), "--config", folder + "/none.yaml"}, log);
    REQUIRE(m.wait(10) == 78);
    CHECK(m.log().find(folder + "/none.yaml: cannot read config file") != std::string::npos);
}

TEST_CASE("persontrackd --check-config checks the MQTT url and files, naming the key",
          "[config][e2e][mqtt]") {
    // Proves --check-config says what the start would refuse about output.mqtt: a URL of the
    // wrong form, and a CA, certificate, key or password file that cannot be read (missing, a
    // directory, a FIFO, which must not hang the check): one line naming where and the key, exit
    // 78; readable files and a good URL pass (the broker is not contacted).
    const auto dir = pt_test::scratch_dir("check-config-mqtt");
    const std::string log = (dir / "out.log").string(), yaml = (dir / "p.yaml").string();
    const std::string ca = (dir / "ca.crt").string(), pw = (dir / "pw").string();
    const std::string fifo = (dir / "fifo").string();
    std::ofstream(ca) << "-----BEGIN CERTIFICATE-----\n";
    std::ofstream(pw) << "secret\n";
    std::filesystem::remove(fifo);
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    auto check = [&](const std::string& body) {
        std::ofstream(yaml) << "sensor:\n  metadata: " << small_capture().meta
                            << "\noutput:\n  mqtt:\n"
                            << body;
        pt_test::Child c({pt_test::persontrackd_bin(), "--config", yaml, "--check-config"}, log);
        const int rc = c.wait(20);
        return std::make_pair(rc, lines_of(c.log()));
    };
    const auto ok = check("    url: mqtts://127.0.0.1:8883\n    ca_file: " + ca +
                          "\n    password_file: " + pw + "\n");
    CHECK(ok.first == 0);
    const auto url = check("    url: http://127.0.0.1:1883\n");
    CHECK(url.first == 78);
    REQUIRE(url.second.size() == 1);
    CHECK(url.second[0].find(yaml + ":5:10: output.mqtt.url: expected mqtt://") !=
          std::string::npos);
    const auto missing = check(
        "    url: mqtts://127.0.0.1:8883\n    ca_file: " + (dir / "none.crt").string() + "\n");
    CHECK(missing.first == 78);
    CHECK(missing.second ==
          std::vector<std::string>{"persontrackd: " + yaml +
                                   ":6:14: output.mqtt.ca_file: cannot read '" +
                                   (dir / "none.crt").string() + "': No such file or directory"});
    const auto folder =
        check("    url: mqtt://127.0.0.1:1883\n    password_file: " + dir.string() + "\n");
    CHECK(folder.first == 78);
    CHECK(folder.second == std::vector<std::string>{"persontrackd: " + yaml +
                                                    ":6:20: output.mqtt.password_file: cannot "
                                                    "read '" +
                                                    dir.string() + "': is a directory"});
    const auto pipe = check("    url: mqtts://127.0.0.1:8883\n    key_file: " + fifo + "\n");
    CHECK(pipe.first == 78);
    REQUIRE(pipe.second.size() == 1);
    CHECK(pipe.second[0].find("output.mqtt.key_file: cannot read '" + fifo +
                              "': not a regular file") != std::string::npos);
}

TEST_CASE("persontrackd log.level: debug adds a line per scan, trace the packet anomalies",
          "[daemon][log]") {
    // Proves the levels print more: at debug one summary line per processed scan (none at
    // info), at trace a line naming a packet anomaly, held to one per kind per 10 s however
    // many such packets come.
    const Capture& cap = small_capture();
    const auto dir = pt_test::scratch_dir("log-levels");
    const std::regex frame_line(R"(\[debug\] frame \d+: \d+ tracks, .* pipeline [0-9.]+ ms)");
    for (const std::string level : {"debug", "info"}) {
        INFO(level);
        pt_test::Child d({pt_test::persontrackd_bin(), "--replay", cap.pcap, "--rate", "4", "--set",
                          "output.tcp.listen=", "--set", "log.level=" + level},
                         (dir / (level + ".log")).string());
        REQUIRE(d.wait(20) == 0);
        const int processed = d.wait_log_int(R"(stopped after (\d+) frames)", 1);
        REQUIRE(processed > 0);
        CHECK(count_lines(d.log(), frame_line) ==
              (level == "debug" ? static_cast<size_t>(processed) : 0));
    }

    pt_test::Child d(pt_test::loopback_daemon_args(cap.meta, {"--set", "log.level=trace"}),
                     (dir / "trace.log").string());
    const pt_test::Ports ports = pt_test::wait_ports(d, 10);
    REQUIRE(ports.lidar > 0);
    {
        namespace asio = boost::asio;
        asio::io_context io;
        asio::ip::udp::socket tx(io, asio::ip::udp::v4());
        const std::vector<uint8_t> junk(100, 0xab);  // no lidar packet has 100 bytes
        for (int i = 0; i < 300; ++i)
            tx.send_to(asio::buffer(junk),
                       {asio::ip::make_address("127.0.0.1"), static_cast<uint16_t>(ports.lidar)});
    }
    REQUIRE(d.wait_log("[trace] packet dropped: size fits no packet", 5));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    d.signal(SIGTERM);
    CHECK(d.wait(5) == 0);
    CHECK(count_lines(d.log(), std::regex(R"(\[trace\] packet dropped: size fits)")) == 1);
}

TEST_CASE("persontrackd SIGHUP names the changed keys that only a restart applies",
          "[daemon][reload]") {
    // Proves a reload that changes sensor.* or output.tcp.listen says in one line that those
    // were not applied (the daemon keeps its sockets), while a reload changing only applied
    // keys says nothing of the kind.
    const Capture& cap = small_capture();
    const auto dir = pt_test::scratch_dir("reload-ignored");
    const std::string cfg = (dir / "c.yaml").string();
    const auto config = [&](const std::string& lidar_port, const std::string& listen,
                            const std::string& status) {
        std::ofstream(cfg) << "sensor:\n  metadata: " << cap.meta
                           << "\n  bind: 127.0.0.1\n  lidar_port: " << lidar_port
                           << "\n  imu_port: 0\noutput:\n  tcp:\n    listen: \"" << listen
                           << "\"\n  status_interval_s: " << status << "\n";
    };
    config("0", "127.0.0.1:0", "1.0");
    pt_test::Child d({pt_test::persontrackd_bin(), "--config", cfg}, (dir / "d.log").string());
    REQUIRE(pt_test::wait_ports(d, 10).tcp > 0);

    config("0", "127.0.0.1:0", "0.5");  // applied keys only
    d.signal(SIGHUP);
    REQUIRE(d.wait_log("reloaded " + cfg, 5));
    config("7777", "127.0.0.1:7", "0.5");
    d.signal(SIGHUP);
    REQUIRE(d.wait_log(
        "[warning] reload: output.tcp.listen, sensor.lidar_port changed but only apply at a "
        "restart; still running with the old values",
        5));
    d.signal(SIGTERM);
    CHECK(d.wait(5) == 0);
    CHECK(count_lines(d.log(), std::regex("only apply at a restart")) == 1);
}
