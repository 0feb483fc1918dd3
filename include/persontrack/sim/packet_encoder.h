// Lidar packet ENCODER: the inverse of the decoder, filling packets from a staggered LidarScan.
#pragma once

#include <cstdint>
#include <vector>

#include "persontrack/ouster/lidar_scan.h"
#include "persontrack/ouster/packet_format.h"

namespace persontrack::sim {

// Writes columns [first_col, first_col + columns_per_packet) of scan into out
// (pf.lidar_packet_size bytes). Profiles: LEGACY and RNG19_RFL8_SIG16_NIR16.
void encode_lidar_packet(const ouster::PacketFormat& pf, const ouster::LidarScan& scan,
                         int first_col, uint8_t* out);

// All packets of a scan, in column order.
std::vector<std::vector<uint8_t>> encode_lidar_packets(const ouster::PacketFormat& pf,
                                                       const ouster::LidarScan& scan);

}  // namespace persontrack::sim
