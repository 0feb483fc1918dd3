// Byte layout of Ouster lidar packets for each UDP profile, and field accessors on raw buffers.
#pragma once

#include <cstddef>
#include <cstdint>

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
