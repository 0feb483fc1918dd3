// Junk that looks like the sensor (issue 20): a flood of datagrams of exactly the capture's
// lidar packet size, from the sensor's own address, beside a real-rate replay of a simulated
// capture: random bytes, and real packets of the capture with one field corrupted (frame id,
// measurement id, status, encoder). Before packet_check.h / stream_gate.h such a flood made
// the daemon see thousands of "sensor restarts", log a line for each, process 6x the frames
// and stream tracks that differed from the offline replay in a quarter of the frames.
#include <catch2/catch.hpp>
#include <regex>

#include "persontrack/io/pcap_reader.h"
#include "persontrack/ouster/metadata.h"
#include "persontrack/ouster/packet_format.h"
#include "reliability/daemon_harness.h"

using nlohmann::json;
namespace ouster = persontrack::ouster;

namespace {

// The kinds of junk, and the STATUS reason each must be counted under.
enum Kind { Random, FrameId, ColumnFrameId, MeasurementId, Status, Encoder, kKinds };
const char* const kReason[kKinds] = {"status",         "stream", "frame_id",
                                     "measurement_id", "status", "encoder"};

struct Capture {
    ouster::PacketFormat pf;
    std::vector<std::vector<uint8_t>> lidar;  // the capture's own lidar packets
};

Capture load(const pt_rel::SimCapture& cap) {
    std::ifstream in(cap.meta);
    std::stringstream text;
    text << in.rdbuf();
    Capture c;
    c.pf = ouster::make_packet_format(ouster::parse_metadata(text.str()));
    persontrack::io::PcapReader reader(cap.pcap);
    persontrack::io::UdpDatagram d;
    while (reader.next(d))
        if (d.payload.size() == c.pf.lidar_packet_size) c.lidar.push_back(d.payload);
    return c;
}

// Column n of a packet being corrupted.
uint8_t* col_at(const ouster::PacketFormat& pf, int n, std::vector<uint8_t>& buf) {
    return buf.data() + pf.packet_header_size + size_t(n) * pf.col_size;
}

template <typename T>
void poke(uint8_t* p, T v) {
    std::memcpy(p, &v, sizeof v);
}
template <typename T>
T peek(const uint8_t* p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

// One junk datagram of kind k (LEGACY layout: the capture is LEGACY, checked by the test).
void make_junk(const Capture& c, Kind k, std::mt19937& rng, std::vector<uint8_t>& buf) {
    const auto& pf = c.pf;
    if (k == Random) {
        buf.resize(pf.lidar_packet_size);
        for (auto& b : buf) b = uint8_t(rng());
        return;
    }
    buf = c.lidar[rng() % c.lidar.size()];
    uint8_t* col = col_at(pf, int(rng() % unsigned(pf.columns_per_packet)), buf);
    const uint16_t frame = peek<uint16_t>(ouster::nth_col(pf, 0, buf.data()) + 10);
    const uint16_t other = uint16_t(frame + 1 + rng() % 65535);  // never the real one
    switch (k) {
        case FrameId:  // the whole packet claims another frame: self-consistent, off-stream
            for (int i = 0; i < pf.columns_per_packet; ++i)
                poke<uint16_t>(col_at(pf, i, buf) + 10, other);
            break;
        case ColumnFrameId:
            poke<uint16_t>(col + 10, other);
            break;
        case MeasurementId:
            poke<uint16_t>(col + 8, uint16_t(peek<uint16_t>(col + 8) + 1 + rng() % 4000));
            break;
        case Status:  // neither valid (all ones) nor invalid (zero)
            poke<uint32_t>(col + pf.col_size - 4, uint32_t(1 + rng() % 0xfffffffeu));
            break;
        case Encoder:
            poke<uint32_t>(col + 12, uint32_t(peek<uint32_t>(col + 12) + 1 + rng() % 90000));
            break;
        default:
            break;
    }
}

int log_lines(const std::string& text, const std::string& what) {
    int n = 0;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) n += line.find(what) != std::string::npos;
    return n;
}

}  // namespace

TEST_CASE(
    "persontrackd under a flood of sensor-sized junk from the sensor's address keeps every "
    "frame, counts every packet by reason and logs a handful of lines",
    "[hostile][daemon][junk]") {
    // Proves: structurally bad or off-stream packets of the sensor's exact size never reach
    // the batcher's state (tracks equal to the offline replay in every frame, no restart, no
    // mode mismatch), every one is counted under its reason, and the log stays short.
    const auto& cap = pt_rel::sim_capture("demo-512x10", "512x10", 100);
    const Capture c = load(cap);
    REQUIRE(c.pf.profile == ouster::LidarProfile::Legacy);
    REQUIRE(c.lidar.size() == 3200u);
    const auto ref = pt_rel::offline_tracks(cap, pt_test::scratch_dir("junk-ref"));
    REQUIRE(ref.size() == 100u);

    const auto dir = pt_test::scratch_dir("sensor-junk");
    pt_test::Child daemon(pt_rel::daemon_args(cap.meta), (dir / "daemon.log").string(),
                          pt_rel::child_env());
    const pt_rel::Ports ports = pt_rel::wait_ports(daemon);
    REQUIRE(ports.tcp > 0);
    REQUIRE(ports.lidar > 0);
    pt_test::LineClient client(static_cast<uint16_t>(ports.tcp));
    REQUIRE(client.connected());
    const int lines_before = log_lines(daemon.log(), "persontrackd:");

    std::array<std::atomic<uint64_t>, kKinds> made{};
    auto junk = [&](std::mt19937& rng, std::vector<uint8_t>& buf) {
        const Kind k = Kind(rng() % kKinds);
        make_junk(c, k, rng, buf);
        ++made[k];
    };
    const double r = pt_rel::kSendRate;  // half under sanitizers
    pt_test::Child sender({pt_test::persontrack_bin(), "sensor-replay", cap.pcap, "--dest",
                           "127.0.0.1", "--lidar-port", std::to_string(ports.lidar), "--imu-port",
                           std::to_string(ports.imu), "--rate", std::to_string(r)},
                          (dir / "sender.log").string());
    pt_rel::Stream stream;
    uint64_t sent = 0;
    {
        // From 127.0.0.1, the sensor's own address here: the source filter cannot help.
        pt_rel::UdpFlood flood("127.0.0.1", ports.lidar, 3000 * r, junk, 5);
        REQUIRE(flood.ok());
        pt_rel::read_stream(client, stream, 3.0 / r, [](const pt_rel::Stream&) { return false; });
        flood.stop();
        sent = flood.sent();
    }
    pt_rel::read_stream(client, stream, 60, [&](const pt_rel::Stream& s) {
        return sender.wait(0) >= 0 && s.last_status.is_object() &&
               s.last_status["frames_processed"].get<int>() +
                       s.last_status["scans_dropped"].get<int>() >=
                   cap.frames;
    });
    // Two more STATUS lines so the counters include every datagram.
    pt_rel::read_stream(client, stream, 5, [](const pt_rel::Stream&) { return true; });
    pt_rel::read_stream(client, stream, 5, [](const pt_rel::Stream&) { return true; });
    CHECK(sender.wait(10) == 0);
    CHECK(daemon.running());
    daemon.signal(SIGTERM);
    CHECK(daemon.wait(5) == 0);
    const std::string log = daemon.log();
    INFO(log);
    const json& st = stream.last_status;
    REQUIRE(st.is_object());
    INFO("status " << st.dump());
    INFO("junk sent " << sent);

    CHECK(sent > uint64_t(3000 * r * 3 * 0.8));
    // No junk packet moved the batcher: no restart, no mode change, every real frame whole.
    CHECK(st["init_id_changes"] == 0);
    CHECK(st["frame_id_resets"] == 0);
    CHECK(st["scans_mode_mismatch"] == 0);
    CHECK(st["scans_complete"] == 100);
    CHECK(st["packets"] == 3200);
    CHECK(st["packets_late"] == 0);
    const int dropped = st["scans_dropped"].get<int>();
    if (!pt_rel::kSanitized) CHECK(dropped == 0);
    CHECK(int(stream.tracks.size()) + dropped == 100);
    if (dropped == 0) CHECK(pt_rel::differing_frames(ref, stream.tracks) == 0);
    // Every junk packet counted, each under its reason (a few may die in a full kernel buffer
    // on this shared machine; never more than were sent).
    const uint64_t bad = st["packets_bad"].get<uint64_t>();
    CHECK(bad <= sent);
    CHECK(bad >= sent * 98 / 100);
    std::map<std::string, uint64_t> expect;
    for (int k = 0; k < kKinds; ++k) expect[kReason[k]] += made[k];
    for (const auto& [reason, n] : expect) {
        INFO(reason << ": " << n << " sent");
        CHECK(st["packets_bad_reasons"][reason].get<uint64_t>() <= n);
        CHECK(st["packets_bad_reasons"][reason].get<uint64_t>() >= n * 95 / 100);
    }
    // A handful of log lines: none of the flood's (no restart, mismatch or per-packet lines).
    const int lines = log_lines(log, "persontrackd:") - lines_before;
    CHECK(lines <= 5);
    CHECK(log_lines(log, "[warning]") + log_lines(log, "[error]") <= 1);
    CHECK(stream.errors.empty());
    // The figures for docs/reliability.md ("Sensor-sized junk").
    std::printf(
        "sensor-sized junk: %llu sent in 3 s, %llu counted bad %s; %d frames processed, %d "
        "differing from the offline replay, %d log lines\n",
        (unsigned long long)sent, (unsigned long long)bad, st["packets_bad_reasons"].dump().c_str(),
        st["frames_processed"].get<int>(),
        dropped == 0 ? pt_rel::differing_frames(ref, stream.tracks) : -1, lines);
}
