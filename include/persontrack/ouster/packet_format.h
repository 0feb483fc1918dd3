// Byte layout of Ouster lidar packets for each UDP profile, and field accessors on raw buffers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "persontrack/ouster/sensor_info.h"

namespace persontrack::ouster {

struct PacketFormat {
    LidarProfile profile = LidarProfile::Legacy;
    int pixels_per_column = 0;
    int columns_per_packet = 16;
    int columns_per_frame = 0;
    size_t packet_header_size = 0;  // 0 LEGACY, 32 otherwise
    size_t col_header_size = 16;    // 16 LEGACY, 12 otherwise
    size_t channel_data_size = 12;  // bytes per pixel
    size_t col_footer_size = 4;     // 4 LEGACY (status word), 0 otherwise
    size_t packet_footer_size = 0;  // 0 LEGACY, 32 otherwise
    size_t col_size = 0;
    size_t lidar_packet_size = 0;
    bool dual = false;
};

// One field of a pixel's channel block: `bytes` little-endian bytes at `offset`, then
// (value >> shift) & mask, then << scale (RNG15 ranges count 8 mm). bytes 0: not in the profile.
struct FieldLayout {
    uint8_t offset = 0, bytes = 0, shift = 0, scale = 0;
    uint32_t mask = 0;
};

// The one table of each profile's pixel layout (ouster_client parsing.cpp), used by the
// batcher's decoder and the digest alike.
struct ChannelLayout {
    FieldLayout range, range2, signal, signal2, reflectivity, reflectivity2, near_ir, flags, flags2;
    int raw_words = 0;  // 32-bit words per pixel block the SDK digests as RAW32_WORDn (0: LEGACY)
};

inline constexpr ChannelLayout kLegacyLayout{
    {0, 4, 0, 0, 0x000fffff}, {}, {6, 2, 0, 0, 0xffff}, {}, {4, 1, 0, 0, 0xff},  // FW 1.x: u16
    {}, {8, 2, 0, 0, 0xffff}, {3, 1, 4, 0, 0x0f}, {}, 0};
inline constexpr ChannelLayout kRng19Layout{
    {0, 4, 0, 0, 0x0007ffff}, {}, {6, 2, 0, 0, 0xffff}, {}, {4, 1, 0, 0, 0xff},
    {}, {8, 2, 0, 0, 0xffff}, {2, 1, 3, 0, 0x1f}, {}, 3};
inline constexpr ChannelLayout kRng15Layout{
    {0, 2, 0, 3, 0x7fff}, {}, {}, {}, {2, 1, 0, 0, 0xff}, {}, {3, 1, 0, 4, 0xff}, {1, 1, 7, 0, 0x01},
    {}, 1};
inline constexpr ChannelLayout kDualLayout{
    {0, 4, 0, 0, 0x0007ffff}, {4, 4, 0, 0, 0x0007ffff}, {8, 2, 0, 0, 0xffff},
    {10, 2, 0, 0, 0xffff},    {3, 1, 0, 0, 0xff},       {7, 1, 0, 0, 0xff},
    {12, 2, 0, 0, 0xffff},    {2, 1, 3, 0, 0x1f},       {6, 1, 3, 0, 0x1f},
    4};

constexpr const ChannelLayout& channel_layout(LidarProfile p) {
    switch (p) {
        case LidarProfile::Legacy: return kLegacyLayout;
        case LidarProfile::RNG19_RFL8_SIG16_NIR16: return kRng19Layout;
        case LidarProfile::RNG15_RFL8_NIR8: return kRng15Layout;
        case LidarProfile::RNG19_RFL8_SIG16_NIR16_DUAL: return kDualLayout;
    }
    return kLegacyLayout;
}

// A field's value from the pixel block at px (0 when the profile has no such field).
inline uint32_t read_field(const FieldLayout& f, const uint8_t* px) {
    uint32_t v = 0;
    for (int i = f.bytes - 1; i >= 0; --i) v = (v << 8) | px[f.offset + i];
    return ((v >> f.shift) & f.mask) << f.scale;
}

// The layout field of an SDK field name ("RANGE", "FLAGS2", ...); nullptr for RAW32_WORDn.
const FieldLayout* field_by_name(const ChannelLayout& layout, const std::string& name);

PacketFormat make_packet_format(LidarProfile profile, int pixels_per_column, int columns_per_packet,
                                int columns_per_frame);
PacketFormat make_packet_format(const SensorInfo& info);

// Every profile this build decodes, for "which profile does this packet size fit" messages.
bool profile_for_packet_size(size_t size, int pixels_per_column, int columns_per_packet,
                             LidarProfile& out);

// Packet header (FW 2.2+ profiles; zeros for LEGACY).
struct LidarPacketHeader {
    uint16_t packet_type = 0;
    uint16_t frame_id = 0;
    uint32_t init_id = 0;     // 24 bits
    uint64_t prod_sn = 0;     // 40 bits
    uint8_t alert_flags = 0;  // byte 12 (FW 3.x: cursor/overflow/active)
    uint8_t countdown_thermal_shutdown = 0;
    uint8_t countdown_shot_limiting = 0;
    uint8_t thermal_shutdown = 0;
    uint8_t shot_limiting = 0;
};
LidarPacketHeader read_packet_header(const PacketFormat& pf, const uint8_t* packet);

// Column accessors: col points at the start of column n of a packet (see nth_col).
const uint8_t* nth_col(const PacketFormat& pf, int n, const uint8_t* packet);
uint64_t col_timestamp(const PacketFormat& pf, const uint8_t* col);
uint16_t col_measurement_id(const PacketFormat& pf, const uint8_t* col);
uint32_t col_status(const PacketFormat& pf, const uint8_t* col);
uint16_t col_frame_id(const PacketFormat& pf, const uint8_t* col);  // LEGACY only
uint32_t col_encoder(const PacketFormat& pf, const uint8_t* col);   // LEGACY only

// FW 3.x packets end with a CRC64 (ECMA-182, reflected) of everything before it.
uint64_t crc64(const uint8_t* data, size_t size);
bool packet_crc_ok(const PacketFormat& pf, const uint8_t* packet, size_t size);

}  // namespace persontrack::ouster
