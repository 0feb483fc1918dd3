// Structural packet checks (packet_check.h) and the stream gate (stream_gate.h): each way a
// packet of the right size can be wrong is rejected under its own reason before it reaches
// the batcher's state, real packets (all profiles, zero-filled invalid columns, another lidar
// mode's) pass, and no single forged packet restarts or moves the batcher.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "packet_builder.h"
#include "persontrack/ouster/imu_packet.h"
#include "persontrack/ouster/packet_check.h"
#include "persontrack/ouster/scan_batcher.h"

using namespace persontrack::ouster;
using pt_test::build_packet;
using pt_test::PacketSpec;
using pt_test::store;

namespace {

SensorInfo sensor(LidarProfile p, int w = 512) {
    SensorInfo info;
    info.udp_profile_lidar = p;
    info.header_type = default_header_type(p);
    info.pixels_per_column = 16;
    info.columns_per_frame = w;
    info.columns_per_packet = 16;
    info.frames_per_second = 10;
    info.pixel_shift_by_row.assign(16, 0);
    return info;
}

PacketReject check(const SensorInfo& info, const std::vector<uint8_t>& p,
                   PacketSummary* out = nullptr) {
    PacketSummary s;
    const PacketReject r =
        check_lidar_packet(make_packet_format(info), column_period_ns(info), p.data(), p.size(), s);
    if (out) *out = s;
    return r;
}

uint8_t* col(const PacketFormat& pf, std::vector<uint8_t>& p, int n) {
    return p.data() + pf.packet_header_size + size_t(n) * pf.col_size;
}

// Every profile of the current SDK (packet_format.h's table).
std::vector<LidarProfile> all_profiles() {
    std::vector<LidarProfile> out;
    for (const ProfileSpec& spec : kProfiles) out.push_back(spec.profile);
    return out;
}

std::vector<std::vector<uint8_t>> frame(const PacketFormat& pf, uint16_t id, uint32_t init = 7) {
    std::vector<std::vector<uint8_t>> out;
    for (int m = 0; m < pf.columns_per_frame; m += 16) {
        PacketSpec s;
        s.frame_id = id;
        s.first_col = m;
        s.init_id = init;
        out.push_back(build_packet(pf, s));
    }
    return out;
}

}  // namespace

TEST_CASE("real-looking packets of every profile pass the structural check", "[packet_check]") {
    for (LidarProfile p : all_profiles()) {
        INFO(to_string(p));
        const SensorInfo info = sensor(p);
        const PacketFormat pf = make_packet_format(info);
        PacketSpec s;
        s.frame_id = 9;
        s.first_col = 496;  // the last packet of the frame
        PacketSummary sum;
        CHECK(check(info, build_packet(pf, s), &sum) == PacketReject::None);
        CHECK(sum.frame_id == 9);
        CHECK(sum.first_id == 496);
        CHECK_FALSE(sum.other_mode);
        CHECK(sum.column_period_ns == Approx(1e9 / 5120).epsilon(0.01));
    }
}

TEST_CASE("blocked columns zero-filled by the firmware pass", "[packet_check]") {
    // Some firmware zero-fill status, measurement id, encoder, frame id and timestamp of
    // columns outside the azimuth window; the valid ones still carry the packet's identity.
    const SensorInfo info = sensor(LidarProfile::Legacy);
    const PacketFormat pf = make_packet_format(info);
    PacketSpec s;
    s.frame_id = 3;
    s.first_col = 32;
    auto p = build_packet(pf, s);
    for (int i : {0, 1, 15}) std::memset(col(pf, p, i), 0, pf.col_size);
    PacketSummary sum;
    CHECK(check(info, p, &sum) == PacketReject::None);
    CHECK(sum.first_id == 32);
    s.status = 0;  // a packet wholly outside the window
    CHECK(check(info, build_packet(pf, s)) == PacketReject::None);
}

TEST_CASE("each structural fault is rejected under its own reason", "[packet_check]") {
    const SensorInfo info = sensor(LidarProfile::Legacy);
    const PacketFormat pf = make_packet_format(info);
    PacketSpec s;
    s.frame_id = 5;
    s.first_col = 64;
    const auto good = build_packet(pf, s);
    REQUIRE(check(info, good) == PacketReject::None);
    auto p = good;
    store<uint32_t>(col(pf, p, 4) + pf.col_size - 4, 0x00000001u);  // neither valid nor invalid
    CHECK(check(info, p) == PacketReject::Status);
    p = good;
    store<uint16_t>(col(pf, p, 7) + 8, 75);  // out of sequence
    CHECK(check(info, p) == PacketReject::MeasurementId);
    p = good;
    store<uint32_t>(col(pf, p, 2) + 12, 12345);  // not id x 90112 / 512
    CHECK(check(info, p) == PacketReject::Encoder);
    p = good;
    store<uint16_t>(col(pf, p, 9) + 10, 6);  // one column claims another frame
    CHECK(check(info, p) == PacketReject::FrameId);
    p = good;
    store<uint64_t>(col(pf, p, 8), 1);  // one timestamp off the line
    CHECK(check(info, p) == PacketReject::Timestamp);
    p = good;
    for (int i = 0; i < 16; ++i)  // 3x the column period: no lidar mode's
        store<uint64_t>(col(pf, p, i), 1000000000ull + uint64_t(i) * 585937);
    CHECK(check(info, p) == PacketReject::Timestamp);
    s.first_col = 512;  // ids past the width, with this width's encoder counts
    CHECK(check(info, build_packet(pf, s)) == PacketReject::MeasurementId);
    CHECK(check(info, std::vector<uint8_t>(good.begin(), good.end() - 1)) == PacketReject::Size);

    const SensorInfo info2 = sensor(LidarProfile::RNG19_RFL8_SIG16_NIR16);
    const PacketFormat pf2 = make_packet_format(info2);
    auto q = build_packet(pf2, PacketSpec{});
    store<uint16_t>(q.data(), 2);  // not a lidar packet
    CHECK(check(info2, q) == PacketReject::PacketType);
    q = build_packet(pf2, PacketSpec{});
    store<uint16_t>(col(pf2, q, 3) + 10, 0x8001);  // reserved status bits set
    CHECK(check(info2, q) == PacketReject::Status);
}

TEST_CASE("a sensor in another lidar mode passes as such, not as junk", "[packet_check]") {
    // 1024-column packets under 512-column metadata: their own encoder step and column period
    // agree with each other, so the daemon's mode check can tell the user (mode_check.h).
    const SensorInfo meta = sensor(LidarProfile::Legacy, 512);
    const PacketFormat wide = make_packet_format(sensor(LidarProfile::Legacy, 1024));
    PacketSpec s;
    s.first_col = 1008;
    PacketSummary sum;
    CHECK(check(meta, build_packet(wide, s), &sum) == PacketReject::None);
    CHECK(sum.other_mode);
    CHECK(sum.column_period_ns == Approx(1e9 / 10240).epsilon(0.01));
}

TEST_CASE("random datagrams of the sensor's size are rejected by every profile", "[packet_check]") {
    std::mt19937 rng(3);
    for (LidarProfile p : all_profiles()) {
        const SensorInfo info = sensor(p);
        std::vector<uint8_t> b(make_packet_format(info).lidar_packet_size);
        int passed = 0;
        for (int i = 0; i < 2000; ++i) {
            for (auto& x : b) x = uint8_t(rng());
            passed += check(info, b) == PacketReject::None;
        }
        CHECK(passed == 0);
    }
}

TEST_CASE("one forged packet never restarts or moves the batcher", "[packet_check][batcher]") {
    for (LidarProfile p : {LidarProfile::Legacy, LidarProfile::RNG19_RFL8_SIG16_NIR16}) {
        INFO(to_string(p));
        ScanBatcher b(sensor(p));
        const PacketFormat& pf = b.format();
        LidarScan out;
        int scans = 0;
        auto feed = [&](const std::vector<uint8_t>& pk) {
            scans += b.add(pk.data(), pk.size(), out);
        };
        for (const auto& pk : frame(pf, 100)) feed(pk);
        auto next = frame(pf, 101);
        for (int i = 0; i < 10; ++i) feed(next[size_t(i)]);
        // Real packets of frame 101 (their time says so) with the frame id changed to one far
        // behind, far ahead, the next frame, or (FW 2.2+) with another init_id.
        PacketSpec s;
        s.first_col = 160;
        s.frame_seq = 101;
        s.init_id = 7;
        for (uint16_t forged : {uint16_t(3), uint16_t(900), uint16_t(102)}) {
            s.frame_id = forged;
            feed(build_packet(pf, s));
        }
        s.frame_id = 101;
        s.init_id = 8;
        if (p != LidarProfile::Legacy) feed(build_packet(pf, s));
        for (size_t i = 10; i < next.size(); ++i) feed(next[i]);
        for (const auto& pk : frame(pf, 102)) feed(pk);
        const auto& c = b.counters();
        CHECK(c.init_id_changes == 0);
        CHECK(c.frame_id_resets == 0);
        CHECK(c.late_packets == 0);
        CHECK(c.complete_scans == 3);  // 100, 101, 102: none cut short
        CHECK(c.incomplete_scans == 0);
        CHECK(scans == 3);
        CHECK(reject_count(c, PacketReject::Stream) == (p == LidarProfile::Legacy ? 3u : 4u));
    }
}

TEST_CASE("a restart is believed after a short run of agreeing packets",
          "[packet_check][batcher]") {
    // LEGACY has no init_id: frame ids far behind, from 4 agreeing packets on, are a restart.
    ScanBatcher b(sensor(LidarProfile::Legacy));
    const PacketFormat& pf = b.format();
    LidarScan out;
    for (const auto& pk : frame(pf, 5000)) b.add(pk.data(), pk.size(), out);
    auto after = frame(pf, 2);
    for (int i = 0; i < StreamGate::kConfirmPackets - 1; ++i) {
        b.add(after[size_t(i)].data(), after[size_t(i)].size(), out);
        CHECK(b.counters().frame_id_resets == 0);
    }
    int scans = 0;
    for (size_t i = StreamGate::kConfirmPackets - 1; i < after.size(); ++i)
        scans += b.add(after[i].data(), after[i].size(), out);
    CHECK(b.counters().frame_id_resets == 1);
    CHECK(reject_count(b.counters(), PacketReject::Stream) == 0);  // the run's packets were used
    REQUIRE(scans == 1);
    CHECK(out.frame_id == 2);
    CHECK(out.valid_columns == 512);  // whole: no packet of the new stream was lost
}

TEST_CASE("a stream's first packets survive a burst of forged ones before it is believed",
          "[packet_check][batcher]") {
    // Before the stream is anchored each packet that extends no run starts one; a burst of more
    // forged packets than there are runs (a flood while the sender is descheduled) evicted the
    // real stream's two-packet run and lost its packets (a flake of the sensor-junk test).
    ScanBatcher b(sensor(LidarProfile::Legacy));
    const PacketFormat& pf = b.format();
    LidarScan out;
    int scans = 0;
    auto feed = [&](const std::vector<uint8_t>& pk) { scans += b.add(pk.data(), pk.size(), out); };
    auto first = frame(pf, 100);
    feed(first[0]);
    feed(first[1]);
    constexpr int kForged = 3 * StreamGate::kRuns / 2;
    PacketSpec s;
    s.frame_seq = 100;  // the real frame's time, each claiming a frame of its own
    for (int k = 0; k < kForged; ++k) {
        s.frame_id = uint16_t(2000 + 10 * k);
        s.first_col = 16 * (k % 32);
        feed(build_packet(pf, s));
    }
    for (size_t i = 2; i < first.size(); ++i) feed(first[i]);
    for (const auto& pk : frame(pf, 101)) feed(pk);
    const auto& c = b.counters();
    CHECK(c.complete_scans == 2);  // 100 and 101, whole
    CHECK(c.incomplete_scans == 0);
    CHECK(scans == 2);
    CHECK(reject_count(c, PacketReject::Stream) == uint64_t(kForged));
}

TEST_CASE("a one-packet capture still decodes at flush", "[packet_check][batcher]") {
    ScanBatcher b(sensor(LidarProfile::RNG15_RFL8_NIR8));
    auto pk = frame(b.format(), 4);
    LidarScan out;
    CHECK_FALSE(b.add(pk.back().data(), pk.back().size(), out));  // held: one packet proves nothing
    CHECK(b.flush(out));
    CHECK(out.frame_id == 4);
    CHECK(b.counters().packets == 1);
}

TEST_CASE("IMU packets: real-looking ones are plausible, junk is not", "[packet_check][imu]") {
    ImuSample s;
    s.sys_timestamp_ns = 515838579790;
    s.accel_timestamp_ns = 515838794380;
    s.gyro_timestamp_ns = 515839016690;
    s.accel_g[2] = 1.01f;
    s.gyro_dps[0] = 0.45f;
    uint8_t buf[kImuPacketSize];
    write_imu_packet(s, buf);
    CHECK(imu_packet_plausible(buf, sizeof buf));
    CHECK_FALSE(imu_packet_plausible(buf, 47));
    ImuSample bad = s;
    bad.accel_g[1] = std::nanf("");
    write_imu_packet(bad, buf);
    CHECK_FALSE(imu_packet_plausible(buf, sizeof buf));
    bad = s;
    bad.gyro_timestamp_ns += 5000000000ull;  // 5 s apart from the others
    write_imu_packet(bad, buf);
    CHECK_FALSE(imu_packet_plausible(buf, sizeof buf));
    std::mt19937 rng(11);
    int passed = 0;
    for (int i = 0; i < 5000; ++i) {
        for (auto& x : buf) x = uint8_t(rng());
        passed += imu_packet_plausible(buf, sizeof buf);
    }
    CHECK(passed == 0);
}
