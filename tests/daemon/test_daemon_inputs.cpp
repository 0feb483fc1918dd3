// The daemon's UDP input variants over loopback, in process: IPv6, dual stack, multicast group,
// source-address filter. Each sends a simulated capture and reads the daemon's own counters.
#include <boost/asio/ip/multicast.hpp>
#include <catch2/catch.hpp>

#include "daemon/sim_sender.h"

namespace pd = persontrack::daemon;

namespace {

constexpr int kFrames = 12;
const char* kGroup = "239.255.76.1";

// Whether this host delivers a multicast datagram sent to kGroup back to a local member.
bool multicast_loopback_works() {
    namespace asio = boost::asio;
    using asio::ip::udp;
    try {
        asio::io_context io;
        udp::socket rx(io, udp::endpoint(udp::v4(), 0));
        rx.set_option(asio::ip::multicast::join_group(asio::ip::make_address(kGroup)));
        udp::socket tx(io, udp::v4());
        const char ping[] = "ping";
        tx.send_to(asio::buffer(ping),
                   udp::endpoint(asio::ip::make_address(kGroup), rx.local_endpoint().port()));
        rx.non_blocking(true);
        char buf[16];
        for (int i = 0; i < 50; ++i) {
            boost::system::error_code ec;
            if (rx.receive(asio::buffer(buf), 0, ec) == sizeof ping && !ec) return true;
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
    } catch (const std::exception&) {
    }
    return false;
}

bool all_processed(const pd::DaemonSnapshot& s, int frames) {
    return s.scans_complete >= uint64_t(frames) &&
           s.frames_processed + s.scans_dropped >= s.scans_complete;
}

// Every packet counted once, every frame a complete scan that reached the pipeline.
void check_everything_arrived(const pd::DaemonSnapshot& s, const pt_test::SimPackets& p) {
    CHECK(s.lidar_packets == p.lidar);
    CHECK(s.imu_packets == p.imu);
    CHECK(s.filtered == 0);
    CHECK(s.scans_complete == uint64_t(p.frames));
    CHECK(s.scans_incomplete == 0);
    CHECK(s.lost_packets == 0);
    CHECK(s.late_packets == 0);
    CHECK(s.frames_processed + s.scans_dropped == uint64_t(p.frames));
    CHECK(s.frames_processed > 0);
}

}  // namespace

TEST_CASE("persontrackd input: IPv6 loopback and dual-stack binds receive every packet",
          "[daemon][input]") {
    // Proves the receive sockets work for IPv6 senders (bind ::1) and that a dual-stack bind
    // (::) also takes IPv4 senders, through batching to the pipeline.
    const auto& p = pt_test::sim_packets(kFrames);
    std::string bind, dest;
    SECTION("bind ::1, sender ::1") {
        bind = "::1";
        dest = "::1";
    }
    SECTION("bind :: (dual stack), sender 127.0.0.1") {
        bind = "\"::\"";  // quoted: a bare :: is a YAML mapping
        dest = "127.0.0.1";
    }
    pd::Daemon d(pt_test::loopback_config(p.meta, bind), pt_test::in_process());
    d.start();
    REQUIRE(d.lidar_port() > 0);
    REQUIRE(d.imu_port() != d.lidar_port());
    CHECK(pt_test::send_packets(p, dest, d.lidar_port(), d.imu_port()) == p.datagrams.size());
    const auto s =
        pt_test::wait_snapshot(d, [](const auto& x) { return all_processed(x, kFrames); });
    check_everything_arrived(s, p);
}

TEST_CASE("persontrackd input: packets from another address are dropped and counted",
          "[daemon][input]") {
    // Proves sensor.source_filter: a foreign sender (127.0.0.2) is counted as filtered and
    // never reaches the batcher (no packet, no scan), also while it is the only sender; the
    // sensor's own address (127.0.0.1) then gets everything through. Both bind kinds, since a
    // dual-stack socket sees IPv4 senders as ::ffff:a.b.c.d.
    const auto& p = pt_test::sim_packets(kFrames);
    std::string bind;
    SECTION("bind 127.0.0.1") { bind = "127.0.0.1"; }
    SECTION("bind :: (dual stack)") { bind = "\"::\""; }
    pd::Daemon d(pt_test::loopback_config(p.meta, bind, {{"sensor.source_filter", "127.0.0.1"}}),
                 pt_test::in_process());
    d.start();

    REQUIRE(pt_test::send_packets(p, "127.0.0.1", d.lidar_port(), d.imu_port(), "127.0.0.2") ==
            p.datagrams.size());
    const uint64_t all = p.lidar + p.imu;
    auto s = pt_test::wait_snapshot(
        d, [&](const auto& x) { return x.filtered >= all; }, 5);
    CHECK(s.filtered == all);
    CHECK(s.lidar_packets == 0);
    CHECK(s.imu_packets == 0);
    CHECK(s.scans_complete + s.scans_incomplete == 0);
    CHECK(s.frames_processed == 0);

    REQUIRE(pt_test::send_packets(p, "127.0.0.1", d.lidar_port(), d.imu_port(), "127.0.0.1") ==
            p.datagrams.size());
    s = pt_test::wait_snapshot(d, [](const auto& x) { return all_processed(x, kFrames); });
    CHECK(s.filtered == all);  // nothing more filtered
    CHECK(s.lidar_packets == p.lidar);
    CHECK(s.imu_packets == p.imu);
    CHECK(s.scans_complete == uint64_t(kFrames));
    CHECK(s.lost_packets == 0);
}

TEST_CASE("persontrackd input: multicast group", "[daemon][input]") {
    // Proves sensor.multicast_group: both sockets join the group and get every packet sent to
    // the group address (and only there: nothing is sent to the daemon's unicast address).
    if (!multicast_loopback_works()) {
        PT_SKIP("this host does not deliver multicast to " << kGroup << " back to a local member");
    }
    const auto& p = pt_test::sim_packets(kFrames);
    pd::Daemon d(pt_test::loopback_config(p.meta, "0.0.0.0", {{"sensor.multicast_group", kGroup}}),
                 pt_test::in_process());
    d.start();
    CHECK(pt_test::send_packets(p, kGroup, d.lidar_port(), d.imu_port()) == p.datagrams.size());
    const auto s =
        pt_test::wait_snapshot(d, [](const auto& x) { return all_processed(x, kFrames); });
    check_everything_arrived(s, p);
}
