// Packet layouts and the CRC: sizes of every profile against the real captures' packet sizes.
#include <catch2/catch.hpp>
#include <cstring>
#include <string>

#include "persontrack/ouster/packet_format.h"

using namespace persontrack::ouster;

// Proves the four layouts add up to the packet sizes of the real sensors in ouster-samples.
TEST_CASE("packet sizes match real sensors for every profile") {
    CHECK(make_packet_format(LidarProfile::Legacy, 32, 16, 1024).lidar_packet_size == 6464);
    CHECK(make_packet_format(LidarProfile::Legacy, 128, 16, 1024).lidar_packet_size == 24896);
    CHECK(make_packet_format(LidarProfile::Legacy, 64, 16, 1024).lidar_packet_size == 12608);
    CHECK(
        make_packet_format(LidarProfile::RNG19_RFL8_SIG16_NIR16, 128, 16, 1024).lidar_packet_size ==
        24832);
    CHECK(make_packet_format(LidarProfile::RNG15_RFL8_NIR8, 128, 16, 1024).lidar_packet_size ==
          8448);
    CHECK(make_packet_format(LidarProfile::RNG19_RFL8_SIG16_NIR16_DUAL, 32, 16, 1024)
              .lidar_packet_size == 8448);
    LidarProfile p{};
    REQUIRE(profile_for_packet_size(24832, 128, 16, p));
    CHECK(p == LidarProfile::RNG19_RFL8_SIG16_NIR16);
    CHECK_FALSE(profile_for_packet_size(1000, 128, 16, p));
}

// Proves the CRC is the CRC-64/XZ variant (standard check value of "123456789").
TEST_CASE("crc64 is CRC-64/XZ") {
    const char* s = "123456789";
    CHECK(crc64(reinterpret_cast<const uint8_t*>(s), 9) == 0x995DC9BBDF1939FAull);
    CHECK(crc64(nullptr, 0) == 0);
}

// Proves header fields are read from their FW 2.2+ byte offsets (a hand-built header).
TEST_CASE("packet header fields come from their byte offsets") {
    PacketFormat pf = make_packet_format(LidarProfile::RNG19_RFL8_SIG16_NIR16, 16, 16, 512);
    std::string buf(pf.lidar_packet_size, '\0');
    auto* b = reinterpret_cast<uint8_t*>(&buf[0]);
    b[0] = 1;                                                           // packet_type
    b[2] = 0x34, b[3] = 0x12;                                           // frame_id
    b[4] = 0x01, b[5] = 0x02, b[6] = 0x03;                              // init_id (24 bits)
    b[7] = 0xaa, b[8] = 0xbb, b[9] = 0xcc, b[10] = 0xdd, b[11] = 0xee;  // prod_sn (40 bits)
    b[16] = 7, b[17] = 9, b[18] = 0xf1, b[19] = 0xf2;
    const LidarPacketHeader h = read_packet_header(pf, b);
    CHECK(h.packet_type == 1);
    CHECK(h.frame_id == 0x1234);
    CHECK(h.init_id == 0x030201);
    CHECK(h.prod_sn == 0xeeddccbbaaull);
    CHECK(h.countdown_thermal_shutdown == 7);
    CHECK(h.countdown_shot_limiting == 9);
    CHECK(h.thermal_shutdown == 1);
    CHECK(h.shot_limiting == 2);
}
