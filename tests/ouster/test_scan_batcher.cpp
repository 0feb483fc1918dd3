// Scan batcher on generated packets: every profile, loss, reordering, wrap-around, restarts, CRC.
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <random>

#include "packet_builder.h"
#include "persontrack/ouster/scan_batcher.h"

using namespace persontrack::ouster;
using pt_test::build_packet;
using pt_test::PacketSpec;

namespace {

SensorInfo sensor(LidarProfile p, int h = 16, int w = 512) {
    SensorInfo info;
    info.udp_profile_lidar = p;
    info.header_type = default_header_type(p);
    info.pixels_per_column = h;
    info.columns_per_frame = w;
    info.columns_per_packet = 16;
    info.pixel_shift_by_row.assign(h, 0);
    return info;
}

// All packets of one frame, in order.
std::vector<std::vector<uint8_t>> frame_packets(const PacketFormat& pf, uint16_t frame,
                                                uint32_t init_id = 0x123456, bool crc = false) {
    std::vector<std::vector<uint8_t>> out;
    for (int m = 0; m < pf.columns_per_frame; m += pf.columns_per_packet) {
        PacketSpec s;
        s.frame_id = frame;
        s.first_col = m;
        s.init_id = init_id;
        s.with_crc = crc;
        out.push_back(build_packet(pf, s));
    }
    return out;
}

struct Feed {
    ScanBatcher b;
    std::vector<LidarScan> scans;
    explicit Feed(const SensorInfo& info) : b(info) {}
    void add(const std::vector<uint8_t>& p) {
        LidarScan s;
        if (b.add(p.data(), p.size(), s)) scans.push_back(s);
    }
    void flush() {
        LidarScan s;
        while (b.flush(s)) scans.push_back(s);
    }
};

void check_pixels(const LidarScan& s, int frame, const std::vector<int>& lost_cols = {},
                  bool has_nir = true) {
    for (int r = 0; r < s.h; ++r)
        for (int c = 0; c < s.w; ++c) {
            const bool lost = std::count(lost_cols.begin(), lost_cols.end(), c) > 0;
            const size_t i = size_t(r) * s.w + c;
            if (lost) {
                REQUIRE(s.range[i] == 0);
                REQUIRE(s.reflectivity[i] == 0);
                REQUIRE(s.near_ir[i] == 0);
            } else {
                REQUIRE(s.range[i] == pt_test::test_range(frame, r, c));
                REQUIRE(s.reflectivity[i] == pt_test::test_refl(r, c));
                REQUIRE(s.near_ir[i] == (has_nir ? pt_test::test_nir(r, c) : 0));
            }
        }
}

}  // namespace

// Proves each profile's channel layout round-trips through the batcher into the right pixels:
// packets written at the SDK's bit positions (packet_builder.h, its own table) decode to the
// values written, for all 13 profiles of the current SDK (FUSA with its own header).
TEST_CASE("every profile decodes into the right pixels") {
    for (const ProfileSpec& spec : kProfiles) {
        const LidarProfile p = spec.profile;
        const ChannelLayout& layout = spec.layout;
        for (int h : {16, 32, 64, 128}) {
            INFO(to_string(p) << " " << h);
            const SensorInfo info = sensor(p, h, 512);
            Feed f(info);
            for (const auto& pk : frame_packets(f.b.format(), 10)) f.add(pk);
            REQUIRE(f.scans.size() == 1);  // complete: emitted on its last packet
            const LidarScan& s = f.scans[0];
            CHECK(s.frame_id == 10);
            CHECK(s.valid_columns == 512);
            check_pixels(s, 10, {}, layout.near_ir.bytes > 0);
            if (layout.signal.bytes > 0)
                CHECK(s.signal[5 * 512 + 7] == pt_test::test_signal(5, 7));
            else
                CHECK(s.signal[5 * 512 + 7] == 0);
            REQUIRE(layout.dual() == !s.range2.empty());
            if (layout.dual()) {
                const uint32_t r2 = pt_test::test_range(10, 3, 9) / 2;
                CHECK(s.range2[3 * 512 + 9] ==
                      (p == LidarProfile::RNG19_RFL8_SIG16_NIR16_DUAL ? r2 : r2 & ~7u));
                if (layout.signal2.bytes > 0)
                    CHECK(s.signal2[3 * 512 + 9] == pt_test::test_signal(3, 9) + 1);
                CHECK(s.reflectivity2[3 * 512 + 9] == pt_test::test_refl(3, 9) + 1);
            }
            CHECK(s.measurement_id[100] == 100);
            PacketSpec at;
            at.frame_id = 10;
            CHECK(s.timestamp[100] == pt_test::column_time(f.b.format(), at, 100));
            CHECK(f.b.counters().complete_scans == 1);
            CHECK(f.b.counters().lost_columns == 0);
        }
    }
}

// Proves lost packets become zero columns, counted, and the frame still comes out.
TEST_CASE("lost packets are zero-filled and counted") {
    Feed f(sensor(LidarProfile::RNG19_RFL8_SIG16_NIR16));
    auto a = frame_packets(f.b.format(), 5);
    auto b = frame_packets(f.b.format(), 6);
    for (size_t i = 0; i < a.size(); ++i)
        if (i != 3) f.add(a[i]);  // columns 48..63 lost
    // A recycled output buffer must not leak old data into lost columns: reuse one.
    for (const auto& pk : b) f.add(pk);
    REQUIRE(f.scans.size() == 2);
    std::vector<int> lost;
    for (int c = 48; c < 64; ++c) lost.push_back(c);
    check_pixels(f.scans[0], 5, lost);
    CHECK(f.scans[0].status[50] == 0);
    CHECK(f.scans[0].valid_columns == 512 - 16);
    check_pixels(f.scans[1], 6);
    CHECK(f.b.counters().lost_columns == 16);
    CHECK(f.b.counters().incomplete_scans == 1);
    CHECK(f.b.counters().complete_scans == 1);
}

// Proves the swapped-out buffer reuse zero-fills: a scan decoded into a dirty buffer is clean.
TEST_CASE("reusing one output scan never leaks an old frame into lost columns") {
    ScanBatcher b(sensor(LidarProfile::Legacy));
    LidarScan out;
    int emitted = 0;
    for (int frame = 0; frame < 6; ++frame) {
        auto pk = frame_packets(b.format(), uint16_t(frame));
        for (size_t i = 0; i < pk.size(); ++i) {
            if (frame % 2 == 1 && i == 7) continue;  // odd frames lose columns 112..127
            if (b.add(pk[i].data(), pk[i].size(), out)) {
                ++emitted;
                const int f = out.frame_id;
                std::vector<int> lost;
                if (f % 2 == 1)
                    for (int c = 112; c < 128; ++c) lost.push_back(c);
                check_pixels(out, f, lost);
            }
        }
    }
    CHECK(emitted >= 5);
}

// Proves frame ids wrap from 65535 to 0 without treating the new frame as late.
TEST_CASE("frame_id wrap-around") {
    Feed f(sensor(LidarProfile::RNG15_RFL8_NIR8));
    for (uint16_t frame : {uint16_t(65534), uint16_t(65535), uint16_t(0), uint16_t(1)})
        for (const auto& pk : frame_packets(f.b.format(), frame)) f.add(pk);
    REQUIRE(f.scans.size() == 4);
    CHECK(f.scans[2].frame_id == 0);
    CHECK(f.scans[3].frame_id == 1);
    CHECK(f.b.counters().late_packets == 0);
    CHECK(f.b.counters().complete_scans == 4);
}

// Proves a packet arriving slightly out of order across a frame boundary still lands in its
// frame, and one arriving after its frame was emitted is counted late and dropped.
TEST_CASE("reordered packets within the window are kept and later ones are late") {
    Feed f(sensor(LidarProfile::RNG19_RFL8_SIG16_NIR16));
    auto a = frame_packets(f.b.format(), 100);
    auto b = frame_packets(f.b.format(), 101);
    // a's packet 30 arrives after b's first packet.
    for (int i = 0; i < 32; ++i)
        if (i != 30) f.add(a[i]);
    f.add(b[0]);
    f.add(a[30]);
    CHECK(f.scans.size() == 1);  // a completes with its straggler
    for (int i = 1; i < 32; ++i) f.add(b[i]);
    REQUIRE(f.scans.size() == 2);
    check_pixels(f.scans[0], 100);
    check_pixels(f.scans[1], 101);
    CHECK(f.b.counters().lost_columns == 0);
    f.add(a[5]);  // far too late
    CHECK(f.b.counters().late_packets == 1);
}

// Proves a frame missing its tail is emitted once the next frame passes the reorder window.
TEST_CASE("an unfinished frame is emitted after the reorder window") {
    Feed f(sensor(LidarProfile::Legacy));
    auto a = frame_packets(f.b.format(), 7);
    auto b = frame_packets(f.b.format(), 8);
    for (int i = 0; i < 31; ++i) f.add(a[i]);  // last packet lost
    for (int i = 0; i < ScanBatcher::kReorderPackets; ++i) f.add(b[i]);
    REQUIRE(f.scans.size() == 1);
    CHECK(f.scans[0].frame_id == 7);
    CHECK(f.b.counters().lost_columns == 16);
}

// Proves a packet two frames ahead closes the open frame at once.
TEST_CASE("a jump of two frames closes the open scan") {
    Feed f(sensor(LidarProfile::Legacy));
    auto a = frame_packets(f.b.format(), 7);
    for (int i = 0; i < 10; ++i) f.add(a[i]);
    f.add(frame_packets(f.b.format(), 9)[0]);
    REQUIRE(f.scans.size() == 1);
    CHECK(f.scans[0].frame_id == 7);
    CHECK(f.b.counters().lost_columns == 512 - 160);
}

// Proves invalid columns (status bit 0 clear) are kept as received-but-invalid, and a packet
// whose measurement ids lie past the width (without a wider mode's own encoder counts) is
// rejected whole before it touches the scan.
TEST_CASE("invalid columns and bad measurement ids are dropped and counted") {
    Feed f(sensor(LidarProfile::RNG19_RFL8_SIG16_NIR16));
    auto a = frame_packets(f.b.format(), 3);
    PacketSpec s;
    s.frame_id = 3;
    s.first_col = 16;
    s.status = 0;
    a[1] = build_packet(f.b.format(), s);  // columns 16..31 invalid
    PacketSpec bad;
    bad.frame_id = 3;
    bad.first_col = 512;  // measurement ids 512..527 on a 512-column sensor
    f.add(build_packet(f.b.format(), bad));
    for (const auto& pk : a) f.add(pk);
    REQUIRE(f.scans.size() == 1);
    std::vector<int> invalid;
    for (int c = 16; c < 32; ++c) invalid.push_back(c);
    check_pixels(f.scans[0], 3, invalid);
    CHECK(f.scans[0].valid_columns == 512 - 16);
    CHECK(f.b.counters().invalid_columns == 16);
    CHECK(f.b.counters().lost_columns == 0);  // they were received, just not valid
    CHECK(f.b.counters().rejected[size_t(PacketReject::MeasurementId)] == 1);
    CHECK(f.b.counters().bad_measurement_id == 0);  // no column of it reached the batcher
}

// Proves a sensor restart (new init_id) drops the half-built scan and starts over at any id.
TEST_CASE("an init_id change restarts batching") {
    Feed f(sensor(LidarProfile::RNG19_RFL8_SIG16_NIR16));
    for (const auto& pk : frame_packets(f.b.format(), 500, 1)) f.add(pk);
    auto half = frame_packets(f.b.format(), 501, 1);
    for (int i = 0; i < 10; ++i) f.add(half[i]);
    for (const auto& pk : frame_packets(f.b.format(), 2, 2)) f.add(pk);  // restart: frame 2 < 501
    REQUIRE(f.scans.size() == 2);
    CHECK(f.scans[1].frame_id == 2);
    CHECK(f.scans[1].init_id == 2);
    CHECK(f.b.counters().init_id_changes == 1);
    CHECK(f.b.counters().discarded_scans == 1);
    CHECK(f.b.counters().late_packets == 0);
}

// Proves wrong-size packets are counted drops and produce the plain one-line message.
TEST_CASE("wrong-size packets are counted and explained once") {
    const SensorInfo info = sensor(LidarProfile::Legacy, 32, 1024);
    ScanBatcher b(info);
    const PacketFormat dual =
        make_packet_format(LidarProfile::RNG19_RFL8_SIG16_NIR16_DUAL, 32, 16, 1024);
    std::vector<uint8_t> pk(dual.lidar_packet_size, 0);
    LidarScan s;
    for (int i = 0; i < 1200; ++i) CHECK_FALSE(b.add(pk.data(), pk.size(), s));
    CHECK(b.counters().wrong_size == 1200);
    CHECK(size_mismatch_message(b.counters(), b.format()) ==
          "1200 packets had 8448 bytes but the metadata expects 6464: does udp_profile_lidar "
          "match the capture? (8448 bytes fits RNG19_RFL8_SIG16_NIR16_DUAL)");
    CHECK(size_mismatch_message(BatcherCounters{}, b.format()).empty());
    CHECK_FALSE(b.add(nullptr, 0, s));
}

// Proves CRC checking latches on once a valid CRC is seen, then drops corrupted packets.
TEST_CASE("corrupted packets are dropped once the stream carries CRCs") {
    Feed f(sensor(LidarProfile::RNG15_RFL8_NIR8));
    auto a = frame_packets(f.b.format(), 1, 0x123456, true);
    a[5][200] ^= 0x40;  // one flipped bit
    for (const auto& pk : a) f.add(pk);
    f.flush();
    CHECK(f.b.counters().bad_crc == 1);
    CHECK(f.b.counters().crc_ok == 31);
    REQUIRE(f.scans.size() == 1);
    CHECK(f.b.counters().lost_columns == 16);
    // FW 2.x filler footers (no CRC) are accepted.
    Feed g(sensor(LidarProfile::RNG15_RFL8_NIR8));
    for (const auto& pk : frame_packets(g.b.format(), 1)) g.add(pk);
    CHECK(g.b.counters().bad_crc == 0);
    CHECK(g.scans.size() == 1);
}

// Proves random bytes of the right size never crash the batcher (counted or decoded as data).
TEST_CASE("random packets never crash the batcher") {
    std::mt19937 rng(42);
    for (LidarProfile p :
         {LidarProfile::Legacy, LidarProfile::RNG19_RFL8_SIG16_NIR16, LidarProfile::RNG15_RFL8_NIR8,
          LidarProfile::RNG19_RFL8_SIG16_NIR16_DUAL}) {
        ScanBatcher b(sensor(p, 16, 512));
        LidarScan s;
        for (int i = 0; i < 1000; ++i) {
            const size_t n = (i % 3 == 0) ? size_t(rng() % 5000) : b.format().lidar_packet_size;
            std::vector<uint8_t> pk(n);
            for (auto& x : pk) x = uint8_t(rng());
            if (b.add(pk.data(), pk.size(), s)) CHECK(s.range.size() == size_t(16 * 512));
        }
        while (b.flush(s)) CHECK(s.w == 512);
        const auto& c = b.counters();
        CHECK(c.packets + bad_packets(c) + c.late_packets == 1000);
        CHECK(c.packets == 0);  // random bytes are never self-consistent
    }
}

// Proves an azimuth window (column_window, possibly wrapping past column 0) is honoured: the
// scan completes when the window's columns are in, and columns outside it are not "lost".
TEST_CASE("column_window scans complete on their window and count loss inside it only") {
    for (const std::array<int, 2> window :
         {std::array<int, 2>{128, 383}, std::array<int, 2>{448, 63}}) {
        INFO(window[0] << ".." << window[1]);
        SensorInfo info = sensor(LidarProfile::RNG19_RFL8_SIG16_NIR16);
        info.column_window = window;
        Feed f(info);
        auto in_window = [&](int m) {
            return window[0] <= window[1] ? (m >= window[0] && m <= window[1])
                                          : (m >= window[0] || m <= window[1]);
        };
        for (int frame = 1; frame <= 2; ++frame) {
            auto pk = frame_packets(f.b.format(), uint16_t(frame));
            // Start where the window starts, as the sensor does; frame 2 loses one packet.
            const int first = window[0] / 16;
            for (int k = 0; k < 32; ++k) {
                const int i = (first + k) % 32;
                if (!in_window(i * 16)) continue;
                if (frame == 2 && k == 3) continue;
                f.add(pk[size_t(i)]);
            }
        }
        f.flush();
        REQUIRE(f.scans.size() == 2);
        CHECK(f.scans[0].valid_columns == (window[0] <= window[1] ? 256 : 128));
        CHECK(f.b.counters().complete_scans == 1);  // emitted on its window's last packet
        CHECK(f.b.counters().incomplete_scans == 1);
        CHECK(f.b.counters().lost_columns == 16);
    }
}
