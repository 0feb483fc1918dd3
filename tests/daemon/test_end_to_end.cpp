// The real binaries over loopback: persontrackd fed by `persontrack sensor-replay` at the
// capture's own rate, read by TCP clients, compared with the offline `persontrack replay`.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>

#include "daemon/line_client.h"
#include "daemon/loopback_daemon.h"
#include "daemon/process.h"
#include "persontrack/sim/scenario.h"
#include "persontrack/sim/simulator.h"
#include "support/paths.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Capture {
    std::string pcap, meta;
};

// A simulated scenario (one person walking), made once per test run.
const Capture& sim_capture(int frames) {
    static std::map<int, Capture> made;
    auto it = made.find(frames);
    if (it != made.end()) return it->second;
    const auto dir = pt_test::scratch_dir("e2e");
    Capture c{(dir / ("walk" + std::to_string(frames) + ".pcap")).string(),
              (dir / ("walk" + std::to_string(frames) + ".json")).string()};
    auto scenario = persontrack::sim::load_scenario(
        (pt_test::source_dir() / "tools" / "scenarios" / "demo-512x10.yaml").string());
    persontrack::sim::Simulator sim(scenario, 1);
    persontrack::sim::write_simulation(sim, c.pcap, "", c.meta, frames);
    return made.emplace(frames, c).first->second;
}

std::vector<std::string> daemon_args(const std::string& meta,
                                     const std::string& log_level = "info") {
    return pt_test::loopback_daemon_args(meta, {"--set", "log.level=" + log_level});
}

using pt_test::Ports;

Ports wait_ports(pt_test::Child& d) { return pt_test::wait_ports(d, 10); }

}  // namespace

TEST_CASE("live loopback: daemon tracks equal the offline replay, no loss, SIGTERM exits 0",
          "[e2e]") {
    // Proves the whole live path (UDP receive, batching, queue, worker, TCP) yields the same
    // tracks as the offline runner on the same capture, with no packet lost at real rate.
    const Capture& cap = sim_capture(40);
    const auto dir = pt_test::scratch_dir("e2e-live");
    const std::string ref = (dir / "ref.jsonl").string();
    REQUIRE(pt_test::run_child(
                {pt_test::persontrack_bin(), "replay", cap.pcap, "--meta", cap.meta, "--out", ref},
                (dir / "replay.log").string(), 60) == 0);

    pt_test::Child daemon(daemon_args(cap.meta), (dir / "daemon.log").string());
    const Ports ports = wait_ports(daemon);
    REQUIRE(ports.tcp > 0);
    REQUIRE(ports.lidar > 0);
    pt_test::LineClient client(static_cast<uint16_t>(ports.tcp));
    REQUIRE(client.connected());
    std::string line;
    REQUIRE(client.read_line(line));
    const json version = json::parse(line);
    CHECK(version["class"] == "VERSION");
    CHECK(version["proto_major"] == 1);
    CHECK(version["timestamp_mode"] == "TIME_FROM_INTERNAL_OSC");

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
    // A sanitized worker is 10-20x slower: send at a quarter of the rate so it still takes every
    // scan (the test is about equal tracks and no loss, not about speed).
    const std::string rate = "0.25";
#else
    const std::string rate = "1";
#endif
    pt_test::Child sender({pt_test::persontrack_bin(), "sensor-replay", cap.pcap, "--dest",
                           "127.0.0.1", "--lidar-port", std::to_string(ports.lidar), "--imu-port",
                           std::to_string(ports.imu), "--rate", rate},
                          (dir / "sender.log").string());

    std::map<int, json> live;  // frame_id -> TRACKS
    json last_status;
    client.set_timeout(3.0);
    // Read until every frame of the capture arrived and a STATUS line followed the last one.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < deadline && client.read_line(line)) {
        const json j = json::parse(line);
        const bool sender_done = sender.wait(0) >= 0;
        if (j["class"] == "TRACKS") live[j["frame_id"].get<int>()] = j;
        if (j["class"] == "STATUS") {
            last_status = j;
            if (live.size() >= 40 && sender_done) break;
        }
    }
    CHECK(sender.wait(10) == 0);

    std::ifstream in(ref);
    int compared = 0, tracks_compared = 0;
    while (std::getline(in, line)) {
        const json r = json::parse(line);
        const int fid = r["frame_id"];
        REQUIRE(live.count(fid) == 1);
        const json& l = live[fid];
        CHECK(l["sensor_time_ns"] == r["sensor_time_ns"]);
        REQUIRE(l["tracks"].size() == r["tracks"].size());
        for (size_t i = 0; i < r["tracks"].size(); ++i) {
            const json &a = r["tracks"][i], &b = l["tracks"][i];
            CHECK(a["id"] == b["id"]);
            CHECK(std::abs(a["x"].get<double>() - b["x"].get<double>()) < 0.01);
            CHECK(std::abs(a["y"].get<double>() - b["y"].get<double>()) < 0.01);
            CHECK(std::abs(a["z"].get<double>() - b["z"].get<double>()) < 0.01);
            ++tracks_compared;
        }
        ++compared;
    }
    CHECK(compared == 40);
    CHECK(tracks_compared > 0);  // the walker was tracked, so positions were really compared
    REQUIRE(last_status.is_object());
    CHECK(last_status["packets_lost"] == 0);
    CHECK(last_status["packets_late"] == 0);
    CHECK(last_status["packets_bad"] == 0);
    CHECK(last_status["scans_dropped"] == 0);
    CHECK(last_status["scans_complete"] == 40);
    CHECK(last_status["imu_packets"].get<int>() > 0);

    const auto t0 = std::chrono::steady_clock::now();
    daemon.signal(SIGTERM);
    CHECK(daemon.wait(5) == 0);
    CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 2.0);
    CHECK_FALSE(client.read_line(line));
    CHECK(client.eof());  // closed cleanly (FIN), not left hanging
}

namespace {

// The daemon's RSS may grow at most this much after warm-up (PT_TEST_RSS_GROWTH_KB overrides).
long rss_growth_bound_kb() {
    const char* e = std::getenv("PT_TEST_RSS_GROWTH_KB");
    return e && std::atol(e) > 0 ? std::atol(e) : 20 * 1024;
}

std::vector<std::string> read_lines(const std::string& path) {
    std::ifstream in(path);
    std::vector<std::string> out;
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
}

}  // namespace

TEST_CASE("16 clients, one never reading: the 15 others get every line, memory stays bounded",
          "[e2e]") {
    // Proves slow-client isolation in the real daemon: the stuck client is cut off after its
    // limit; every TRACKS line the daemon wrote (its file sink, checked against its STATUS
    // frames_processed) while a reader was connected reaches that reader, in order, byte for
    // byte; frame ids the daemon skipped are its own counted newest-wins drops; RSS stays flat.
    const Capture& cap = sim_capture(40);
    const auto dir = pt_test::scratch_dir("e2e-clients");
    const std::string all = (dir / "all.jsonl").string();
    std::filesystem::remove(all);
    auto args = daemon_args(cap.meta, "warn");
    args.insert(args.end(),
                {"--replay", cap.pcap, "--rate", "10", "--loop", "--set",
                 "output.tcp.disconnect_dropped=100", "--set", "output.tcp.send_buffer_bytes=8192",
                 "--set", "output.tcp.queue_lines=64", "--set", "output.status_interval_s=0.25",
                 "--set", "output.file.path=" + all, "--set", "log.level=info"});
    pt_test::Child daemon(args, (dir / "daemon.log").string(), pt_test::sanitizer_child_env());
    const int tcp = daemon.wait_log_int(R"(track stream on tcp \S+ \(port (\d+)\))", 10);
    REQUIRE(tcp > 0);

    pt_test::LineClient stuck(static_cast<uint16_t>(tcp), 2048);
    std::vector<std::unique_ptr<pt_test::LineClient>> readers;
    for (int i = 0; i < 15; ++i)
        readers.push_back(std::make_unique<pt_test::LineClient>(static_cast<uint16_t>(tcp)));
    for (auto& r : readers) REQUIRE(r->connected());

    // Each reader keeps the TRACKS lines it got, for 4 s of stream.
    std::vector<std::vector<std::string>> seen(readers.size());
    std::vector<int> errors(readers.size(), 0);
    std::vector<std::thread> threads;
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(4);
    for (size_t i = 0; i < readers.size(); ++i)
        threads.emplace_back([&, i] {
            std::string line;
            while (std::chrono::steady_clock::now() < until && readers[i]->read_line(line)) {
                if (line.rfind(R"({"class":"TRACKS")", 0) == 0) seen[i].push_back(line);
                if (line.rfind(R"({"class":"ERROR")", 0) == 0) ++errors[i];
            }
        });
    std::this_thread::sleep_for(std::chrono::seconds(1));
    const long rss_early = daemon.rss_kb();
    for (auto& t : threads) t.join();
    const long rss_late = daemon.rss_kb();
    daemon.signal(SIGTERM);
    CHECK(daemon.wait(5) == 0);

    // What the daemon produced: its file sink; at each STATUS, TRACKS written == processed.
    std::vector<std::string> produced;
    std::vector<int> produced_ids;
    int statuses = 0;
    uint64_t dropped = 0;
    for (const auto& line : read_lines(all)) {
        const json j = json::parse(line);
        if (j["class"] == "TRACKS") {
            produced.push_back(line);
            produced_ids.push_back(j["frame_id"]);
        } else if (j["class"] == "STATUS") {
            CHECK(j["frames_processed"].get<size_t>() == produced.size());
            dropped = j["scans_dropped"];
            ++statuses;
        }
    }
    REQUIRE(statuses > 4);
    // A skipped frame id is a scan the worker was too busy for (newest wins), counted in
    // scans_dropped; the capture's loop point (39 -> 0) is not a gap.
    uint64_t gaps = 0;
    for (size_t k = 1; k < produced_ids.size(); ++k)
        if (produced_ids[k] != (produced_ids[k - 1] + 1) % 40) ++gaps;
    CHECK(gaps <= dropped);

    for (size_t i = 0; i < seen.size(); ++i) {
        INFO("reader " << i);
        REQUIRE(seen[i].size() > 100);
        CHECK(errors[i] == 0);  // no reader was ever told it lost lines
        // The reader's lines are one unbroken stretch of the daemon's output.
        const auto first = std::find(produced.begin(), produced.end(), seen[i].front());
        REQUIRE(first != produced.end());
        const size_t at = static_cast<size_t>(first - produced.begin());
        REQUIRE(at + seen[i].size() <= produced.size());
        size_t differ = 0;
        for (size_t k = 0; k < seen[i].size(); ++k) differ += seen[i][k] != produced[at + k];
        CHECK(differ == 0);
        CHECK(seen[i].size() + 10 >= seen[0].size());  // all read about the same stretch
    }
    CHECK(rss_early > 0);
    CHECK(rss_late - rss_early < rss_growth_bound_kb());  // bounded queues: nothing piles up
    // The stuck client lost lines and was closed by the server.
    std::string line;
    stuck.set_timeout(0.5);
    int stuck_lines = 0;
    while (stuck.read_line(line)) ++stuck_lines;
    CHECK(stuck.eof());                                          // the server closed it
    CHECK(stuck_lines + 50 < static_cast<int>(seen[0].size()));  // it really lost lines
}

TEST_CASE("bad config files: exact error line and exit code 78", "[config][e2e]") {
    // Proves the CLI surface of the config checks: one line on stderr naming FILE:LINE:COL and
    // the key, and EX_CONFIG, for each kind of mistake the issue lists.
    const auto dir = pt_test::scratch_dir("bad-config");
    struct Case {
        std::string name, yaml, expected;
    };
    const std::string p = (dir / "c.yaml").string();
    const std::vector<Case> cases = {
        {"unknown key", "sensor:\n  lidar_prot: 7502\n",
         "persontrackd: " + p + ":2:3: sensor.lidar_prot: unknown key"},
        {"wrong type", "output:\n  tcp:\n    max_clients: lots\n",
         "persontrackd: " + p + ":3:18: output.tcp.max_clients: expected an integer, got 'lots'"},
        {"negative radius", "pipeline:\n  voxel:\n    radius: -0.1\n",
         "persontrackd: " + p +
             ":3:13: pipeline.voxel.radius: must be greater than 0 and at most 5, got -0.1"},
        {"missing metadata", "sensor:\n  metadata: /nonexistent/sensor.json\n",
         "persontrackd: " + p +
             ":2:13: sensor.metadata: file '/nonexistent/sensor.json' not found (set sensor.host "
             "to fetch it from the sensor)"},
    };
    for (const auto& c : cases) {
        SECTION(c.name) {
            std::ofstream(p) << c.yaml;
            const std::string log = (dir / "out.log").string();
            CHECK(pt_test::run_child({pt_test::persontrackd_bin(), "--config", p, "--check-config"},
                                     log, 10) == 78);
            std::ifstream in(log);
            std::string first;
            std::getline(in, first);
            CHECK(first == c.expected);
        }
    }
}

TEST_CASE("persontrackd --check-config accepts the shipped config once its metadata exists",
          "[config][e2e]") {
    const auto dir = pt_test::scratch_dir("good-config");
    const std::string log = (dir / "out.log").string();
    const auto meta = (pt_test::source_dir() / "pcaps" / "office-walk-512x10.json").string();
    CHECK(pt_test::run_child({pt_test::persontrackd_bin(), "--config",
                              (pt_test::source_dir() / "config" / "persontrack.yaml").string(),
                              "--set", "sensor.metadata=" + meta, "--check-config"},
                             log, 10) == 0);
}
