// Fills lidar packets from a scan with the SDK's byte offsets (ouster_client parsing.cpp).
#include "persontrack/sim/packet_encoder.h"

#include <algorithm>
#include <cstring>

namespace persontrack::sim {

namespace {

template <typename T>
void store(uint8_t* p, T v) {
    std::memcpy(p, &v, sizeof(T));  // little-endian like the sensor
}

}  // namespace

void encode_lidar_packet(const ouster::PacketFormat& pf, const ouster::LidarScan& scan,
                         int first_col, uint8_t* out) {
    std::memset(out, 0, pf.lidar_packet_size);
    const bool legacy = pf.profile == ouster::LidarProfile::Legacy;
    const int w = scan.w, h = scan.h;
    if (!legacy) {
        store<uint16_t>(out + 0, 1);  // packet_type: lidar
        store<uint16_t>(out + 2, scan.frame_id);
        const uint64_t ids =
            (uint64_t(scan.init_id) & 0xffffff) | ((scan.prod_sn & 0xffffffffffull) << 24);
        std::memcpy(out + 4, &ids, 8);
        out[16] = scan.countdown_thermal_shutdown;
        out[17] = scan.countdown_shot_limiting;
        out[18] = scan.thermal_shutdown & 0x0f;
        out[19] = scan.shot_limiting & 0x0f;
    }
    for (int k = 0; k < pf.columns_per_packet; ++k) {
        const int c = first_col + k;
        uint8_t* col = out + pf.packet_header_size + size_t(k) * pf.col_size;
        if (c >= w) continue;  // beyond the frame: left zero (status invalid)
        store<uint64_t>(col + 0, scan.timestamp[size_t(c)]);
        store<uint16_t>(col + 8, uint16_t(c));  // also for columns without data (status 0)
        if (legacy) {
            store<uint16_t>(col + 10, scan.frame_id);
            store<uint32_t>(col + 12, scan.encoder_count[size_t(c)]);
            store<uint32_t>(col + pf.col_size - 4, scan.status[size_t(c)]);
        } else {
            store<uint16_t>(col + 10, uint16_t(scan.status[size_t(c)] & 0xffff));
        }
        uint8_t* px = col + pf.col_header_size;
        for (int r = 0; r < h; ++r, px += pf.channel_data_size) {
            const size_t i = size_t(r) * w + c;
            if (legacy) {
                store<uint32_t>(px + 0, scan.range[i] & 0x000fffff);
                store<uint16_t>(px + 4, scan.reflectivity[i]);
            } else {
                store<uint32_t>(px + 0,
                                (scan.range[i] & 0x0007ffff) |
                                    (uint32_t(scan.flags.empty() ? 0 : scan.flags[i]) << 19));
                px[4] = scan.reflectivity[i];
            }
            store<uint16_t>(px + 6, scan.signal[i]);
            store<uint16_t>(px + 8, scan.near_ir[i]);
        }
    }
}

std::vector<std::vector<uint8_t>> encode_lidar_packets(const ouster::PacketFormat& pf,
                                                       const ouster::LidarScan& scan) {
    std::vector<std::vector<uint8_t>> packets;
    for (int c = 0; c < scan.w; c += pf.columns_per_packet) {
        packets.emplace_back(pf.lidar_packet_size);
        encode_lidar_packet(pf, scan, c, packets.back().data());
    }
    return packets;
}

}  // namespace persontrack::sim
