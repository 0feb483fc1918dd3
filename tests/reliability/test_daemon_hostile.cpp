// Hostile peers against the real persontrackd over loopback: random UDP floods at 10x the
// sensor's packet rate beside a real sensor stream (with and without sensor.source_filter), and
// TCP clients that never read, send garbage, or connect past max_clients.
#include <catch2/catch.hpp>
#include <memory>

#include "persontrack/io/pcap_reader.h"
#include "persontrack/ouster/metadata.h"
#include "persontrack/ouster/packet_format.h"
#include "reliability/daemon_harness.h"

using nlohmann::json;

namespace {

struct Rates {
    double lidar_hz = 0, imu_hz = 0;
    size_t lidar_size = 0;
};

// The capture's own packet rates (what the sensor sends) and its lidar packet size.
Rates capture_rates(const pt_rel::SimCapture& cap) {
    std::ifstream in(cap.meta);
    std::stringstream text;
    text << in.rdbuf();
    const auto info = persontrack::ouster::parse_metadata(text.str());
    Rates r;
    r.lidar_size = persontrack::ouster::make_packet_format(info).lidar_packet_size;
    persontrack::io::PcapReader reader(cap.pcap);
    persontrack::io::UdpDatagram d;
    uint64_t t0 = 0, t1 = 0, lidar = 0, imu = 0;
    while (reader.next(d)) {
        if (t0 == 0) t0 = d.timestamp_ns;
        t1 = d.timestamp_ns;
        lidar += d.payload.size() == r.lidar_size;
        imu += d.payload.size() == 48;
    }
    const double secs = double(t1 - t0) * 1e-9;
    r.lidar_hz = secs > 0 ? double(lidar) / secs : 0;
    r.imu_hz = secs > 0 ? double(imu) / secs : 0;
    return r;
}

struct FloodRun {
    pt_rel::Stream stream;
    uint64_t flood_lidar = 0, flood_imu = 0;
    long rss_warm = -1, rss_end = -1;
    int exit_code = -1;
};

// The capture sent by sensor-replay at its own rate while two floods (10x the lidar and IMU
// packet rates) hit the same ports from flood_ip; read until every frame was processed.
FloodRun flood_run(const pt_rel::SimCapture& cap, const std::string& name,
                   const std::vector<std::string>& extra, const std::string& flood_ip,
                   pt_rel::UdpFlood::Make lidar_junk, pt_rel::UdpFlood::Make imu_junk) {
    const Rates rates = capture_rates(cap);
    REQUIRE(rates.lidar_hz > 100);
    REQUIRE(rates.imu_hz > 10);
    const auto dir = pt_test::scratch_dir(name);
    pt_test::Child daemon(pt_rel::daemon_args(cap.meta, extra), (dir / "daemon.log").string(),
                          pt_rel::child_env());
    const pt_rel::Ports ports = pt_rel::wait_ports(daemon);
    REQUIRE(ports.tcp > 0);
    REQUIRE(ports.lidar > 0);
    REQUIRE(ports.imu > 0);
    pt_test::LineClient client(static_cast<uint16_t>(ports.tcp));
    REQUIRE(client.connected());

    FloodRun run;
    const double r = pt_rel::kSendRate;  // 10x what is sent
    pt_rel::UdpFlood lidar_flood(flood_ip, ports.lidar, 10 * r * rates.lidar_hz, lidar_junk, 1);
    pt_rel::UdpFlood imu_flood(flood_ip, ports.imu, 10 * r * rates.imu_hz, imu_junk, 2);
    REQUIRE(lidar_flood.ok());
    REQUIRE(imu_flood.ok());
    pt_test::Child sender({pt_test::persontrack_bin(), "sensor-replay", cap.pcap, "--dest",
                           "127.0.0.1", "--lidar-port", std::to_string(ports.lidar), "--imu-port",
                           std::to_string(ports.imu), "--rate", std::to_string(r)},
                          (dir / "sender.log").string());
    // Warm-up: the background model is built on the first scans; RSS is sampled after it.
    pt_rel::read_stream(client, run.stream, 20,
                        [](const pt_rel::Stream& s) { return s.tracks.size() >= 10; });
    run.rss_warm = daemon.rss_kb();
    pt_rel::read_stream(client, run.stream, 60, [&](const pt_rel::Stream& s) {
        return sender.wait(0) >= 0 && s.last_status.is_object() &&
               s.last_status["frames_processed"].get<int>() +
                       s.last_status["scans_dropped"].get<int>() >=
                   cap.frames;
    });
    lidar_flood.stop();
    imu_flood.stop();
    run.flood_lidar = lidar_flood.sent();
    run.flood_imu = imu_flood.sent();
    // One more STATUS after the floods stopped, so every datagram is counted.
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    pt_rel::read_stream(client, run.stream, 5, [](const pt_rel::Stream&) { return true; });
    pt_rel::read_stream(client, run.stream, 5, [](const pt_rel::Stream&) { return true; });
    run.rss_end = daemon.rss_kb();
    CHECK(sender.wait(10) == 0);
    CHECK(daemon.running());  // it survived the flood
    daemon.signal(SIGTERM);
    run.exit_code = daemon.wait(5);
    INFO(daemon.log());
    return run;
}

// Every frame was processed with the offline replay's tracks; under sanitizers a frame the
// slowed worker skipped (newest wins) must be counted, and then the tracks cannot be compared.
void check_all_frames(const FloodRun& run, const std::map<int, json>& ref) {
    const json& st = run.stream.last_status;
    const int dropped = st["scans_dropped"].get<int>();
    if (!pt_rel::kSanitized) CHECK(dropped == 0);
    CHECK(static_cast<int>(run.stream.tracks.size()) + dropped == 60);
    if (dropped == 0) CHECK(pt_rel::differing_frames(ref, run.stream.tracks) == 0);
}

}  // namespace

TEST_CASE("persontrackd under a random UDP flood at 10x the packet rate keeps every real frame",
          "[hostile][daemon]") {
    // Proves: junk datagrams of every other size on the lidar and IMU ports are counted drops,
    // the real stream's every frame is processed with the tracks of the clean offline replay,
    // memory stays flat, and the daemon stops cleanly afterwards.
    const auto& cap = pt_rel::sim_capture("demo-512x10", "512x10", 60);
    const auto ref = pt_rel::offline_tracks(cap, pt_test::scratch_dir("hostile-ref"));
    REQUIRE(ref.size() == 60u);
    const size_t lidar_size = capture_rates(cap).lidar_size;
    // Junk of the sensor's exact size from an unfiltered source is indistinguishable from the
    // sensor: that is what sensor.source_filter is for (next test); here every other size.
    const FloodRun run = flood_run(cap, "hostile-flood", {}, "127.0.0.1",
                                   pt_rel::random_datagrams(0, 9000, {lidar_size}),
                                   pt_rel::random_datagrams(0, 200, {48}));
    const json& st = run.stream.last_status;
    REQUIRE(st.is_object());
    INFO("status " << st.dump());
    CHECK(run.flood_lidar > 10 * 600 * 0.8);  // 10x 320 packets/s for the ~6 s stream
    CHECK(st["scans_complete"] == 60);
    CHECK(st["packets_lost"] == 0);
    check_all_frames(run, ref);
    // Every junk datagram that reached the daemon is counted (a few may die in a full kernel
    // buffer on this shared machine, never more than were sent).
    CHECK(st["packets_bad"].get<uint64_t>() >= run.flood_lidar / 2);
    CHECK(st["packets_bad"].get<uint64_t>() <= run.flood_lidar);
    CHECK(run.rss_warm > 0);
    CHECK(run.rss_end - run.rss_warm < 10 * 1024);  // kB
    CHECK(run.exit_code == 0);
}

TEST_CASE("persontrackd with sensor.source_filter: a forged-packet flood never reaches the batcher",
          "[hostile][daemon]") {
    // Proves: with the filter set, floods from another address, including random packets of
    // exactly the sensor's size and IMU-sized ones, are counted as filtered and none is seen by
    // the batcher (no bad packets, tracks equal to the clean offline replay).
    const auto& cap = pt_rel::sim_capture("demo-512x10", "512x10", 60);
    const auto ref = pt_rel::offline_tracks(cap, pt_test::scratch_dir("hostile-filter-ref"));
    REQUIRE(ref.size() == 60u);
    const size_t lidar_size = capture_rates(cap).lidar_size;
    auto forged = [lidar_size](std::mt19937& rng, std::vector<uint8_t>& buf) {
        buf.resize(rng() % 4 ? lidar_size : rng() % 9000);  // mostly the sensor's exact size
        for (auto& b : buf) b = static_cast<uint8_t>(rng());
    };
    auto imu_forged = [](std::mt19937& rng, std::vector<uint8_t>& buf) {
        buf.resize(48);
        for (auto& b : buf) b = static_cast<uint8_t>(rng());
    };
    const FloodRun run =
        flood_run(cap, "hostile-filter", {"--set", "sensor.source_filter=127.0.0.1"}, "127.0.0.2",
                  forged, imu_forged);
    const json& st = run.stream.last_status;
    REQUIRE(st.is_object());
    INFO("status " << st.dump());
    CHECK(st["packets_bad"] == 0);
    CHECK(st["packets_late"] == 0);
    CHECK(st["scans_complete"] == 60);
    CHECK(st["init_id_changes"] == 0);
    CHECK(st["frame_id_resets"] == 0);
    check_all_frames(run, ref);
    const uint64_t sent = run.flood_lidar + run.flood_imu;
    CHECK(st["packets_filtered"].get<uint64_t>() >= sent / 2);
    CHECK(st["packets_filtered"].get<uint64_t>() <= sent);
    CHECK(run.rss_end - run.rss_warm < 10 * 1024);  // kB
    CHECK(run.exit_code == 0);
}

TEST_CASE(
    "persontrackd serves its readers while TCP peers never read, send garbage, or exceed "
    "max_clients",
    "[hostile][daemon]") {
    // Proves the TCP side contains hostile clients: the extra connections are refused with an
    // ERROR line, the garbage sender and the stuck client cost the reader nothing, and a freed
    // slot is usable again.
    const auto& cap = pt_rel::sim_capture("demo-512x10", "512x10", 40);
    const auto dir = pt_test::scratch_dir("hostile-tcp");
    const std::string rate = pt_rel::kSanitized ? "2" : "5";  // x 10 Hz
    pt_test::Child daemon(
        pt_rel::daemon_args(
            cap.meta,
            {"--replay", cap.pcap, "--rate", rate, "--loop", "--set", "output.tcp.max_clients=4",
             "--set", "output.tcp.disconnect_dropped=100", "--set",
             "output.tcp.send_buffer_bytes=8192", "--set", "output.tcp.queue_lines=64"}),
        (dir / "daemon.log").string(), pt_rel::child_env());
    const int tcp = daemon.wait_log_int(R"(track stream on tcp \S+ \(port (\d+)\))", 20);
    REQUIRE(tcp > 0);
    const auto port = static_cast<uint16_t>(tcp);

    pt_test::LineClient reader(port);
    pt_test::LineClient stuck(port, 2048);  // never reads
    int gfd = pt_rel::tcp_connect(port);    // writes garbage, never reads
    REQUIRE(reader.connected());
    REQUIRE(stuck.connected());
    REQUIRE(gfd >= 0);
    const timeval send_timeout{2, 0};  // a send never blocks the test for long
    ::setsockopt(gfd, SOL_SOCKET, SO_SNDTIMEO, &send_timeout, sizeof send_timeout);
    std::string line;
    REQUIRE(reader.read_line(line));  // VERSION: the three are accepted
    std::this_thread::sleep_for(std::chrono::milliseconds(200));

    // Garbage: 4 MB of random bytes, newlines and JSON-looking junk, on its own thread.
    std::atomic<bool> stop_garbage{false};
    std::atomic<uint64_t> garbage_sent{0};
    std::thread garbage_thread([&] {
        std::mt19937 rng(7);
        std::vector<uint8_t> buf(4096);
        while (!stop_garbage && garbage_sent < (4u << 20)) {
            for (auto& b : buf) b = static_cast<uint8_t>(rng());
            buf[0] = '{', buf[1] = '\n';
            const ssize_t n = ::send(gfd, buf.data(), buf.size(), MSG_NOSIGNAL);
            if (n <= 0) break;
            garbage_sent += static_cast<uint64_t>(n);
        }
    });

    // Six connections past the limit (4 = reader, stuck, garbage + one free slot).
    std::vector<std::unique_ptr<pt_test::LineClient>> extra;
    for (int i = 0; i < 7; ++i) extra.push_back(std::make_unique<pt_test::LineClient>(port));
    int refused = 0, accepted = 0;
    for (auto& c : extra) {
        REQUIRE(c->connected());  // the kernel accepts; the daemon then answers
        c->set_timeout(3.0);
        REQUIRE(c->read_line(line));
        const json j = json::parse(line);
        if (j["class"] == "ERROR") {
            CHECK(j["message"].get<std::string>().find("too many clients") != std::string::npos);
            std::string more;
            CHECK_FALSE(c->read_line(more));
            CHECK(c->eof());  // and closed
            ++refused;
        } else {
            CHECK(j["class"] == "VERSION");
            ++accepted;
        }
    }
    CHECK(accepted == 1);
    CHECK(refused == 6);

    // The reader keeps getting consecutive frames for 3 s of this.
    std::vector<int> ids;
    reader.set_timeout(2.0);
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(3);
    while (std::chrono::steady_clock::now() < until && reader.read_line(line)) {
        const json j = json::parse(line);
        if (j["class"] == "TRACKS") ids.push_back(j["frame_id"]);
    }
    stop_garbage = true;
    garbage_thread.join();
    CHECK(garbage_sent > 1u << 20);              // the daemon really read (and discarded) megabytes
    CHECK(ids.size() >= std::stoul(rate) * 20);  // of rate x 10 Hz x 3 s
    int gaps = 0;
    for (size_t k = 1; k < ids.size(); ++k) gaps += ids[k] != (ids[k - 1] + 1) % 40;
    CHECK(gaps <= 3);  // only the worker's own newest-wins skips, if any

    // Freed slots serve new clients: the garbage sender and the accepted extra go away.
    ::close(gfd);
    extra.clear();
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    pt_test::LineClient late(port);
    REQUIRE(late.connected());
    REQUIRE(late.read_line(line));
    CHECK(json::parse(line)["class"] == "VERSION");
    CHECK(daemon.running());
    daemon.signal(SIGTERM);
    CHECK(daemon.wait(5) == 0);
}
