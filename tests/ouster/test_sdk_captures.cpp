// The Ouster SDK's own FW 3.x test captures (../shared/ouster-samples/sdk-tests, README.txt
// there): each test states what the SDK's tests (ouster-sdk tests/, python/tests/) expect of the
// capture, and checks that this decoder gives the same.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "persontrack/io/pcap_scans.h"
#include "persontrack/ouster/imu_packet.h"
#include "persontrack/ouster/metadata.h"
#include "persontrack/ouster/packet_format.h"
#include "support/paths.h"

using namespace persontrack;
using namespace persontrack::ouster;

namespace {

std::string sdk_sample(const std::string& name) {
    return (pt_test::samples_dir() / "sdk-tests" / name).string();
}

std::vector<LidarScan> scans_of(const std::string& pcap, const SensorInfo& info,
                                io::CaptureStats* stats = nullptr) {
    std::vector<LidarScan> scans;
    io::CaptureCallbacks cb;
    cb.on_scan = [&](const LidarScan& s) {
        scans.push_back(s);
        return true;
    };
    const io::CaptureStats st = io::decode_capture(pcap, info, cb);
    if (stats) *stats = st;
    return scans;
}

// The first lidar payload of the metadata's size in a capture.
std::vector<uint8_t> first_lidar_packet(const std::string& pcap, const PacketFormat& pf) {
    io::PcapReader reader(pcap);
    io::UdpDatagram d;
    while (reader.next(d))
        if (d.payload.size() == pf.lidar_packet_size) return d.payload;
    return {};
}

const std::string kFusa = "OS-1-128_767798045_1024x10_20230712_120049";

}  // namespace

// SDK fusa_profile_test.cpp / test_parsing.py: the profile and header are recognised, a packet
// is 16640 bytes, and its header, column headers and column 4's first 16 pixels hold the values
// the SDK's authors checked with a hex editor.
TEST_CASE("FUSA_RNG15_RFL8_NIR8_DUAL capture: header and pixels as the SDK reads them") {
    PT_REQUIRE_SAMPLES();
    const SensorInfo info = load_metadata(sdk_sample(kFusa + ".json"));
    REQUIRE(info.udp_profile_lidar == LidarProfile::FUSA_RNG15_RFL8_NIR8_DUAL);
    CHECK(info.header_type == HeaderType::Fusa);  // no header_type key: the SDK's default
    const PacketFormat pf = make_packet_format(info);
    CHECK(pf.lidar_packet_size == 16640);
    CHECK(pf.pixels_per_column == 128);
    CHECK(pf.dual);
    const std::vector<uint8_t> pk = first_lidar_packet(sdk_sample(kFusa + ".pcap"), pf);
    REQUIRE(pk.size() == 16640);
    const LidarPacketHeader h = read_packet_header(pf, pk.data());
    CHECK(h.packet_type == 1);
    CHECK(h.frame_id == 229);
    CHECK(h.init_id == info.init_id);
    CHECK(std::to_string(h.prod_sn) == info.prod_sn);
    CHECK(h.countdown_thermal_shutdown == 0);
    CHECK(h.countdown_shot_limiting == 0);
    CHECK(h.thermal_shutdown == 0);
    CHECK(h.shot_limiting == 0);
    const uint64_t ts[16] = {647839983424, 647840089656, 647840187456, 647840275096,
                             647840379896, 647840469616, 647840567576, 647840675576,
                             647840768056, 647840861408, 647840965048, 647841059888,
                             647841161128, 647841259968, 647841351568, 647841450008};
    for (int c = 0; c < 16; ++c) {
        const uint8_t* col = nth_col(pf, c, pk.data());
        CHECK(col_timestamp(pf, col) == ts[c]);
        CHECK(col_measurement_id(pf, col) == c);
        CHECK(col_status(pf, col) == 1);
    }
    const uint32_t range[16] = {0,    2328, 2328, 2320, 3096, 2312, 2304, 2280,
                                3056, 2296, 2264, 2256, 3000, 2272, 2240, 2240};
    const uint32_t range2[16] = {0, 0, 0, 0, 0, 0, 0, 0, 480, 0, 0, 0, 448, 0, 0, 0};
    const uint32_t nir[16] = {320, 544, 528, 496, 400, 464, 496, 560,
                              368, 512, 640, 640, 400, 672, 688, 608};
    const uint32_t refl[16] = {3, 26, 31, 32, 13, 38, 44, 45, 1, 58, 60, 61, 1, 67, 68, 72};
    const uint32_t refl2[16] = {0, 0, 0, 0, 0, 0, 0, 0, 6, 0, 0, 0, 3, 0, 0, 0};
    const ChannelLayout& l = channel_layout(pf.profile);
    const uint8_t* col4 = nth_col(pf, 4, pk.data()) + pf.col_header_size;
    for (int px = 0; px < 16; ++px) {
        INFO("pixel " << px);
        const uint8_t* p = col4 + size_t(px) * pf.channel_data_size;
        CHECK(read_field(l.range, p) == range[px]);
        CHECK(read_field(l.range2, p) == range2[px]);
        CHECK(read_field(l.near_ir, p) == nir[px]);
        CHECK(read_field(l.reflectivity, p) == refl[px]);
        CHECK(read_field(l.reflectivity2, p) == refl2[px]);
    }
}

// SDK test_parsing.py test_fusa_reading_pcap: the capture (8 packets, 128 of 1024 columns) is one
// frame; 8 of its FLAGS pixels are set and none of FLAGS2.
TEST_CASE("FUSA capture: one partial frame, 8 FLAGS set, no FLAGS2") {
    PT_REQUIRE_SAMPLES();
    const SensorInfo info = load_metadata(sdk_sample(kFusa + ".json"));
    io::CaptureStats st;
    const auto scans = scans_of(sdk_sample(kFusa + ".pcap"), info, &st);
    REQUIRE(scans.size() == 1);
    const LidarScan& s = scans[0];
    CHECK(s.frame_id == 229);
    CHECK(s.valid_columns == 128);
    CHECK(std::count_if(s.flags.begin(), s.flags.end(), [](uint8_t f) { return f != 0; }) == 8);
    CHECK(std::count_if(s.flags2.begin(), s.flags2.end(), [](uint8_t f) { return f != 0; }) == 0);
    CHECK(st.batcher.packets == 8);
    CHECK(st.imu_datagrams == 2);
    // A column 4 pixel through the batcher equals the packet-level read above.
    CHECK(s.range[1 * s.w + 4] == 2328);
    CHECK(s.range2[8 * s.w + 4] == 480);
}

// SDK test_pcap.py test_packet_reassembly: a stale first fragment precedes a complete packet with
// the same IP id; the complete one is kept and gives one frame, frame id 1778.
TEST_CASE("duplicate_id: one packet, one frame 1778, the stale fragment ignored") {
    PT_REQUIRE_SAMPLES();
    const SensorInfo info = load_metadata(sdk_sample("duplicate_id.json"));
    io::CaptureStats st;
    const auto scans = scans_of(sdk_sample("duplicate_id.pcap"), info, &st);
    REQUIRE(scans.size() == 1);
    CHECK(scans[0].frame_id == 1778);
    CHECK(st.lidar_datagrams == 1);
    CHECK(st.batcher.packets == 1);
}

// empty_pcap: a valid pcap header and no records: no scans, no error, nothing counted as bad.
TEST_CASE("empty_pcap: no packets, no scans, no error") {
    PT_REQUIRE_SAMPLES();
    const SensorInfo info = load_metadata(sdk_sample("empty_pcap.json"));
    io::CaptureStats st;
    CHECK(scans_of(sdk_sample("empty_pcap.pcap"), info, &st).empty());
    CHECK(st.lidar_datagrams == 0);
    CHECK(st.pcap.malformed == 0);
}

// SDK test_packet_iter.py: a Velodyne packet (port 2368) is neither lidar nor IMU and is ignored,
// even with the lidar port pointed at it: it fits no packet of the metadata, a counted drop.
TEST_CASE("a non-Ouster packet is ignored and counted") {
    PT_REQUIRE_SAMPLES();
    SensorInfo info = load_metadata(pt_test::samples_dir() / "OS-0-128-U1_v2.3.0_1024x10.json");
    io::CaptureStats st;
    CHECK(scans_of(sdk_sample("VLI-16-one-packet.pcap"), info, &st).empty());
    CHECK(st.other_datagrams == 1);
    info.udp_port_lidar = 2368;
    CHECK(scans_of(sdk_sample("VLI-16-one-packet.pcap"), info, &st).empty());
    CHECK(st.lidar_datagrams == 1);
    CHECK(st.batcher.wrong_size == 1);
    CHECK(st.batcher.packets == 0);
}

// SDK pcap_test.cpp indexing_multiple_lidar_same_port_*: two sensors send to port 7502 (FUSA
// 128-channel + 64-channel DUAL, same 16640-byte size; or FUSA + LEGACY); with either sensor's
// metadata, one packet makes one frame. (Which sensor's: the SDK tells them apart by serial
// number; this batcher does not yet, see docs/speed.md "Profiles".)
TEST_CASE("same_ports captures: each sensor's metadata gets its own one frame") {
    PT_REQUIRE_SAMPLES();
    for (const std::string base : {"same_ports_nonlegacy", "same_ports"}) {
        for (const std::string n : {".1.json", ".2.non_colliding_imu.json"}) {
            INFO(base << n);
            const SensorInfo info = load_metadata(sdk_sample(base + n));
            io::CaptureStats st;
            const auto scans = scans_of(sdk_sample(base + ".pcap"), info, &st);
            REQUIRE(scans.size() == 1);
            CHECK(st.batcher.packets == 1);
        }
    }
}

// SDK test_open_source.py test_source_no_lidar: IMU (ACCEL32_GYRO32_NMEA, 8 samples a packet)
// and zone packets only, metadata naming RNG19_RFL8_SIG16_NIR16_ZONE16. No lidar frame; every
// IMU sample decodes, and (m/s^2, rad/s in this profile) reads as a sensor at rest: 1 g, ~0 deg/s.
TEST_CASE("imu_zm_no_lidar: FW 3.2 IMU profile decodes, no lidar scans") {
    PT_REQUIRE_SAMPLES();
    const SensorInfo info = load_metadata(sdk_sample("imu_zm_no_lidar_0.json"));
    CHECK(info.udp_profile_lidar == LidarProfile::RNG19_RFL8_SIG16_NIR16_ZONE16);
    CHECK(info.udp_profile_imu == ImuProfile::Accel32Gyro32Nmea);
    CHECK(info.imu_measurements_per_packet == 8);
    const ImuFormat f = make_imu_format(info);
    CHECK(f.packet_size == 452);
    io::PcapReader reader(sdk_sample("imu_zm_no_lidar.pcap"));
    io::UdpDatagram d;
    std::vector<ImuSample> samples, all;
    int imu = 0, other = 0;
    while (reader.next(d)) {
        if (d.dst_port != info.udp_port_imu) {
            ++other;
            continue;
        }
        ++imu;
        REQUIRE(imu_packet_plausible(f, d.payload.data(), d.payload.size()));
        REQUIRE(parse_imu_samples(f, d.payload.data(), d.payload.size(), samples));
        all.insert(all.end(), samples.begin(), samples.end());
    }
    CHECK(imu == 8);
    CHECK(other == 1);  // the zone-monitor packet
    REQUIRE(all.size() == 64);
    for (size_t i = 0; i < all.size(); ++i) {
        const ImuSample& s = all[i];
        const double g = std::sqrt(s.accel_g[0] * s.accel_g[0] + s.accel_g[1] * s.accel_g[1] +
                                   s.accel_g[2] * s.accel_g[2]);
        CHECK(g == Approx(1.0).margin(0.05));
        for (float w : s.gyro_dps) CHECK(std::abs(w) < 3.0f);
        if (i > 0) CHECK(s.sys_timestamp_ns > all[i - 1].sys_timestamp_ns);
    }
    io::CaptureStats st;
    CHECK(scans_of(sdk_sample("imu_zm_no_lidar.pcap"), info, &st).empty());
    CHECK(st.imu_datagrams == 8);
    CHECK(st.batcher.packets == 0);
}
