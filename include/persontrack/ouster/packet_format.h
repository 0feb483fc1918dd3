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
    HeaderType header = HeaderType::Standard;  // FUSA: 8-bit type, 32-bit frame id at byte 4
};

// One field of a pixel's channel block: `bytes` little-endian bytes at `offset`, then
// (value >> shift) & mask, then << scale (RNG15 ranges count 8 mm). bytes 0: not in the profile.
struct FieldLayout {
    uint8_t offset = 0, bytes = 0, shift = 0, scale = 0;
    uint32_t mask = 0;
};

// The SDK's field_info(bit_start, bit_size, upshift) as a FieldLayout, so each profile's table
// below reads as the SDK's (ouster_core parsing.cpp) line for line.
constexpr FieldLayout bits(int bit_start, int bit_size, int upshift = 0) {
    const int shift = bit_start % 8, need = shift + bit_size;
    FieldLayout f;
    f.offset = uint8_t(bit_start / 8);
    f.bytes = uint8_t(need <= 8 ? 1 : need <= 16 ? 2 : 4);
    f.shift = uint8_t(shift);
    f.scale = uint8_t(upshift);
    f.mask = bit_size >= 32 ? 0xffffffffu : (1u << bit_size) - 1u;
    return f;
}

// The pixel layout of one profile, used by the batcher's decoder and the digest alike.
struct ChannelLayout {
    FieldLayout range, range2, signal, signal2, reflectivity, reflectivity2, near_ir, flags, flags2;
    FieldLayout window, zone_mask, red, green, blue;  // FW 3.x fields the pipeline does not use
    int raw_words = 0;  // 32-bit words per pixel block the SDK digests as RAW32_WORDn (0: LEGACY)
    constexpr bool dual() const { return range2.bytes > 0; }
};

// One row per lidar profile of the current SDK: its metadata name, bytes per pixel block and
// layout. Every other fact about a profile (packet size, dual, digest fields) derives from it.
struct ProfileSpec {
    LidarProfile profile;
    const char* name;
    uint8_t channel_bytes;
    ChannelLayout layout;
};

namespace layouts {
// LEGACY: FW 1.x sends REFLECTIVITY as a u16; the SDK (and so this) reads its low 8 bits.
inline constexpr ChannelLayout kLegacy = [] {
    ChannelLayout l;
    l.range = bits(0, 20), l.flags = bits(28, 4), l.reflectivity = bits(32, 8);
    l.signal = bits(48, 16), l.near_ir = bits(64, 16);
    return l;
}();
inline constexpr ChannelLayout kSingle = [] {  // RNG19_RFL8_SIG16_NIR16
    ChannelLayout l;
    l.range = bits(0, 19), l.flags = bits(19, 5), l.reflectivity = bits(32, 8);
    l.signal = bits(48, 16), l.near_ir = bits(64, 16), l.window = bits(88, 8);
    l.raw_words = 3;
    return l;
}();
inline constexpr ChannelLayout kLowBandwidth = [] {  // RNG15_RFL8_NIR8
    ChannelLayout l;
    l.range = bits(0, 15, 3), l.flags = bits(15, 1), l.reflectivity = bits(16, 8);
    l.near_ir = bits(24, 8, 4);
    l.raw_words = 1;
    return l;
}();
inline constexpr ChannelLayout kLowBandwidthWindow = [] {  // RNG15_RFL8_WIN8
    ChannelLayout l;
    l.range = bits(0, 15, 3), l.flags = bits(15, 1), l.reflectivity = bits(16, 8);
    l.window = bits(24, 8);
    l.raw_words = 1;
    return l;
}();
inline constexpr ChannelLayout kDual = [] {  // RNG19_RFL8_SIG16_NIR16_DUAL
    ChannelLayout l;
    l.range = bits(0, 19), l.flags = bits(19, 5), l.reflectivity = bits(24, 8);
    l.range2 = bits(32, 19), l.flags2 = bits(51, 5), l.reflectivity2 = bits(56, 8);
    l.signal = bits(64, 16), l.signal2 = bits(80, 16), l.near_ir = bits(96, 16);
    l.window = bits(120, 8);
    l.raw_words = 4;
    return l;
}();
inline constexpr ChannelLayout kFiveWord = [] {  // FIVE_WORD_PIXEL
    ChannelLayout l = kDual;
    l.window = {};
    l.raw_words = 5;
    return l;
}();
inline constexpr ChannelLayout kDualLowBandwidth = [] {  // (FUSA_)RNG15_RFL8_NIR8_DUAL
    ChannelLayout l;
    l.range = bits(0, 15, 3), l.flags = bits(15, 1), l.reflectivity = bits(16, 8);
    l.near_ir = bits(24, 8, 4);
    l.range2 = bits(32, 15, 3), l.flags2 = bits(47, 1), l.reflectivity2 = bits(48, 8);
    l.window = bits(56, 8);
    l.raw_words = 2;
    return l;
}();
inline constexpr ChannelLayout kZoneLowBandwidth = [] {  // RNG15_RFL8_NIR8_ZONE16
    ChannelLayout l = kLowBandwidth;
    l.zone_mask = bits(32, 16), l.window = bits(48, 8);
    l.raw_words = 2;
    return l;
}();
inline constexpr ChannelLayout kZoneSingle = [] {  // RNG19_RFL8_SIG16_NIR16_ZONE16
    ChannelLayout l;
    l.range = bits(0, 19), l.flags = bits(19, 5), l.reflectivity = bits(32, 8);
    l.window = bits(40, 8), l.signal = bits(48, 16), l.near_ir = bits(64, 16);
    l.zone_mask = bits(80, 16);
    l.raw_words = 3;
    return l;
}();
inline constexpr ChannelLayout kZoneDual = [] {  // RNG19_RFL8_SIG16_ZONE16_DUAL: no NEAR_IR
    ChannelLayout l = kDual;
    l.near_ir = {};
    l.zone_mask = bits(96, 16);
    return l;
}();
inline constexpr ChannelLayout kRgb = [] {  // RNG19_RFL8_SIG16_NIR16_RGB16
    ChannelLayout l;
    l.range = bits(0, 19), l.flags = bits(19, 5), l.reflectivity = bits(24, 8);
    l.signal = bits(32, 16), l.near_ir = bits(48, 16);
    l.red = bits(64, 16), l.green = bits(80, 16), l.blue = bits(96, 16);
    l.raw_words = 4;
    return l;
}();
inline constexpr ChannelLayout kDualRgb = [] {  // RNG19_RFL8_SIG16_NIR16_RGB16_DUAL
    ChannelLayout l = kDual;
    l.window = {};
    l.red = bits(112, 16), l.green = bits(128, 16), l.blue = bits(144, 16);
    l.raw_words = 5;
    return l;
}();
}  // namespace layouts

inline constexpr ProfileSpec kProfiles[] = {
    {LidarProfile::Legacy, "LEGACY", 12, layouts::kLegacy},
    {LidarProfile::RNG19_RFL8_SIG16_NIR16, "RNG19_RFL8_SIG16_NIR16", 12, layouts::kSingle},
    {LidarProfile::RNG15_RFL8_NIR8, "RNG15_RFL8_NIR8", 4, layouts::kLowBandwidth},
    {LidarProfile::RNG19_RFL8_SIG16_NIR16_DUAL, "RNG19_RFL8_SIG16_NIR16_DUAL", 16, layouts::kDual},
    {LidarProfile::FIVE_WORD_PIXEL, "FIVE_WORD_PIXEL", 20, layouts::kFiveWord},
    {LidarProfile::FUSA_RNG15_RFL8_NIR8_DUAL, "FUSA_RNG15_RFL8_NIR8_DUAL", 8,
     layouts::kDualLowBandwidth},
    {LidarProfile::RNG15_RFL8_NIR8_DUAL, "RNG15_RFL8_NIR8_DUAL", 8, layouts::kDualLowBandwidth},
    {LidarProfile::RNG15_RFL8_NIR8_ZONE16, "RNG15_RFL8_NIR8_ZONE16", 8, layouts::kZoneLowBandwidth},
    {LidarProfile::RNG19_RFL8_SIG16_NIR16_ZONE16, "RNG19_RFL8_SIG16_NIR16_ZONE16", 12,
     layouts::kZoneSingle},
    {LidarProfile::RNG15_RFL8_WIN8, "RNG15_RFL8_WIN8", 4, layouts::kLowBandwidthWindow},
    {LidarProfile::RNG19_RFL8_SIG16_ZONE16_DUAL, "RNG19_RFL8_SIG16_ZONE16_DUAL", 16,
     layouts::kZoneDual},
    {LidarProfile::RNG19_RFL8_SIG16_NIR16_RGB16, "RNG19_RFL8_SIG16_NIR16_RGB16", 16, layouts::kRgb},
    {LidarProfile::RNG19_RFL8_SIG16_NIR16_RGB16_DUAL, "RNG19_RFL8_SIG16_NIR16_RGB16_DUAL", 20,
     layouts::kDualRgb},
};

constexpr const ProfileSpec& profile_spec(LidarProfile p) {
    for (const ProfileSpec& s : kProfiles)
        if (s.profile == p) return s;
    return kProfiles[0];
}
constexpr const ChannelLayout& channel_layout(LidarProfile p) { return profile_spec(p).layout; }

// A field's value from the pixel block at px (0 when the profile has no such field).
inline uint32_t read_field(const FieldLayout& f, const uint8_t* px) {
    uint32_t v = 0;
    for (int i = f.bytes - 1; i >= 0; --i) v = (v << 8) | px[f.offset + i];
    return ((v >> f.shift) & f.mask) << f.scale;
}

// The layout field of an SDK field name ("RANGE", "FLAGS2", ...); nullptr for RAW32_WORDn.
const FieldLayout* field_by_name(const ChannelLayout& layout, const std::string& name);

// header: the packet header's layout; by default the SDK's (FUSA for FUSA_RNG15_RFL8_NIR8_DUAL).
PacketFormat make_packet_format(LidarProfile profile, int pixels_per_column, int columns_per_packet,
                                int columns_per_frame);
PacketFormat make_packet_format(LidarProfile profile, int pixels_per_column, int columns_per_packet,
                                int columns_per_frame, HeaderType header);
HeaderType default_header_type(LidarProfile profile);
PacketFormat make_packet_format(const SensorInfo& info);

// Every profile this build decodes, for "which profile does this packet size fit" messages.
bool profile_for_packet_size(size_t size, int pixels_per_column, int columns_per_packet,
                             LidarProfile& out);

// Packet header (FW 2.2+ profiles; zeros for LEGACY). STANDARD and FUSA lay it out differently.
struct LidarPacketHeader {
    uint16_t packet_type = 0;
    uint32_t frame_id = 0;    // 16 bits (STANDARD) or 32 bits (FUSA)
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
