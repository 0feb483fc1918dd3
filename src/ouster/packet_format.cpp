// Packet layouts per profile (ouster_client parsing.cpp offsets) and raw field accessors.
#include "persontrack/ouster/packet_format.h"

#include <array>
#include <boost/endian/conversion.hpp>

namespace persontrack::ouster {

namespace {

// Packets are little-endian (Boost.Endian: a plain load on every target we build for).
inline uint16_t le16(const uint8_t* p) { return boost::endian::load_little_u16(p); }
inline uint32_t le32(const uint8_t* p) { return boost::endian::load_little_u32(p); }
inline uint64_t le64(const uint8_t* p) { return boost::endian::load_little_u64(p); }

}  // namespace

const char* to_string(LidarProfile profile) { return profile_spec(profile).name; }

const FieldLayout* field_by_name(const ChannelLayout& l, const std::string& name) {
    static const std::pair<const char*, FieldLayout ChannelLayout::*> names[] = {
        {"RANGE", &ChannelLayout::range},
        {"RANGE2", &ChannelLayout::range2},
        {"SIGNAL", &ChannelLayout::signal},
        {"SIGNAL2", &ChannelLayout::signal2},
        {"REFLECTIVITY", &ChannelLayout::reflectivity},
        {"REFLECTIVITY2", &ChannelLayout::reflectivity2},
        {"NEAR_IR", &ChannelLayout::near_ir},
        {"FLAGS", &ChannelLayout::flags},
        {"FLAGS2", &ChannelLayout::flags2},
        {"WINDOW", &ChannelLayout::window},
        {"ZONE_MASK", &ChannelLayout::zone_mask},
        {"R", &ChannelLayout::red},
        {"G", &ChannelLayout::green},
        {"B", &ChannelLayout::blue}};
    for (const auto& [n, member] : names)
        if (name == n) return &(l.*member);
    return nullptr;
}

HeaderType default_header_type(LidarProfile profile) {
    return profile == LidarProfile::FUSA_RNG15_RFL8_NIR8_DUAL ? HeaderType::Fusa
                                                              : HeaderType::Standard;
}

PacketFormat make_packet_format(LidarProfile profile, int pixels_per_column, int columns_per_packet,
                                int columns_per_frame) {
    return make_packet_format(profile, pixels_per_column, columns_per_packet, columns_per_frame,
                              default_header_type(profile));
}

PacketFormat make_packet_format(LidarProfile profile, int pixels_per_column, int columns_per_packet,
                                int columns_per_frame, HeaderType header) {
    PacketFormat pf;
    pf.profile = profile;
    pf.pixels_per_column = pixels_per_column;
    pf.columns_per_packet = columns_per_packet;
    pf.columns_per_frame = columns_per_frame;
    const bool legacy = profile == LidarProfile::Legacy;
    pf.packet_header_size = legacy ? 0 : 32;
    pf.col_header_size = legacy ? 16 : 12;
    pf.channel_data_size = profile_spec(profile).channel_bytes;
    pf.col_footer_size = legacy ? 4 : 0;
    pf.packet_footer_size = legacy ? 0 : 32;
    pf.col_size =
        pf.col_header_size + pf.channel_data_size * size_t(pixels_per_column) + pf.col_footer_size;
    pf.lidar_packet_size =
        pf.packet_header_size + pf.col_size * size_t(columns_per_packet) + pf.packet_footer_size;
    pf.dual = channel_layout(profile).dual();
    pf.header = legacy ? HeaderType::Standard : header;
    return pf;
}

PacketFormat make_packet_format(const SensorInfo& info) {
    return make_packet_format(info.udp_profile_lidar, info.pixels_per_column,
                              info.columns_per_packet, info.columns_per_frame, info.header_type);
}

bool profile_for_packet_size(size_t size, int pixels_per_column, int columns_per_packet,
                             LidarProfile& out) {
    // Several profiles share a block size (the first listed, the oldest, is named).
    for (const ProfileSpec& spec : kProfiles) {
        if (make_packet_format(spec.profile, pixels_per_column, columns_per_packet, 0)
                .lidar_packet_size == size) {
            out = spec.profile;
            return true;
        }
    }
    return false;
}

LidarPacketHeader read_packet_header(const PacketFormat& pf, const uint8_t* packet) {
    LidarPacketHeader h;
    if (pf.profile == LidarProfile::Legacy) return h;
    if (pf.header == HeaderType::Fusa) {  // the SDK's FUSA field_info offsets
        h.packet_type = packet[0];
        h.init_id = le32(packet + 0) >> 8;
        h.frame_id = le32(packet + 4);
        h.alert_flags = packet[8];
        h.prod_sn = le64(packet + 11) & 0x000000ffffffffffull;
    } else {
        h.packet_type = le16(packet + 0);
        h.frame_id = le16(packet + 2);
        h.init_id = le32(packet + 4) & 0x00ffffffu;
        h.prod_sn = le64(packet + 7) & 0x000000ffffffffffull;
        h.alert_flags = packet[12];
    }
    h.countdown_thermal_shutdown = packet[16];
    h.countdown_shot_limiting = packet[17];
    h.thermal_shutdown = packet[18] & 0x0f;
    h.shot_limiting = packet[19] & 0x0f;
    return h;
}

const uint8_t* nth_col(const PacketFormat& pf, int n, const uint8_t* packet) {
    return packet + pf.packet_header_size + size_t(n) * pf.col_size;
}

uint64_t col_timestamp(const PacketFormat&, const uint8_t* col) { return le64(col); }

uint16_t col_measurement_id(const PacketFormat&, const uint8_t* col) { return le16(col + 8); }

uint32_t col_status(const PacketFormat& pf, const uint8_t* col) {
    if (pf.profile == LidarProfile::Legacy) return le32(col + pf.col_size - 4);
    return le16(col + 10);
}

uint16_t col_frame_id(const PacketFormat& pf, const uint8_t* col) {
    return pf.profile == LidarProfile::Legacy ? le16(col + 10) : 0;
}

uint32_t col_encoder(const PacketFormat& pf, const uint8_t* col) {
    return pf.profile == LidarProfile::Legacy ? le32(col + 12) : 0;
}

namespace {

// CRC-64/XZ: polynomial 0x42F0E1EBA9EA3693 reflected, init and xorout all ones; slicing-by-8
// tables so a 24 KB packet costs microseconds, not tens of them.
struct CrcTables {
    uint64_t t[8][256];
    CrcTables() {
        const uint64_t poly = 0xC96C5795D7870F42ull;
        for (uint64_t i = 0; i < 256; ++i) {
            uint64_t c = i;
            for (int k = 0; k < 8; ++k) c = (c & 1) ? (c >> 1) ^ poly : c >> 1;
            t[0][i] = c;
        }
        for (int k = 1; k < 8; ++k)
            for (int i = 0; i < 256; ++i) t[k][i] = (t[k - 1][i] >> 8) ^ t[0][t[k - 1][i] & 0xff];
    }
};

}  // namespace

uint64_t crc64(const uint8_t* data, size_t size) {
    static const CrcTables tables;
    const auto& t = tables.t;
    uint64_t crc = ~0ull;
    size_t i = 0;
    for (; i + 8 <= size; i += 8) {
        crc ^= le64(data + i);
        crc = t[7][crc & 0xff] ^ t[6][(crc >> 8) & 0xff] ^ t[5][(crc >> 16) & 0xff] ^
              t[4][(crc >> 24) & 0xff] ^ t[3][(crc >> 32) & 0xff] ^ t[2][(crc >> 40) & 0xff] ^
              t[1][(crc >> 48) & 0xff] ^ t[0][crc >> 56];
    }
    for (; i < size; ++i) crc = t[0][(crc ^ data[i]) & 0xff] ^ (crc >> 8);
    return ~crc;
}

bool packet_crc_ok(const PacketFormat& pf, const uint8_t* packet, size_t size) {
    if (pf.profile == LidarProfile::Legacy || size < 8 || size != pf.lidar_packet_size)
        return false;
    return crc64(packet, size - 8) == le64(packet + size - 8);
}

}  // namespace persontrack::ouster
