// Test helper: builds lidar packets of any profile from known pixel values (the decoder's inverse).
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

#include "persontrack/ouster/packet_format.h"

namespace pt_test {

using persontrack::ouster::LidarProfile;
using persontrack::ouster::PacketFormat;

// The value every test pixel gets, so a decoded scan can be checked pixel by pixel.
inline uint32_t test_range(int frame, int row, int col) {
    return uint32_t((frame * 7919 + row * 131 + col * 17) % 60000 + 8) & ~7u;  // RNG15 keeps 8 mm
}
inline uint8_t test_refl(int row, int col) { return uint8_t(row * 3 + col); }
inline uint16_t test_nir(int row, int col) { return uint16_t((row * 5 + col) % 256) << 4; }
inline uint16_t test_signal(int row, int col) { return uint16_t(row * 1000 + col); }

template <typename T>
void store(uint8_t* p, T v) {
    std::memcpy(p, &v, sizeof v);
}

// Writes value into a pixel block at the SDK's bit position (field_info(bit_start, bit_size,
// upshift)), independently of the decoder's FieldLayout table; bit_size 0: not in the profile.
struct Bits {
    int start = 0, size = 0, upshift = 0;
};
inline void put_bits(uint8_t* px, Bits b, uint32_t value) {
    if (b.size == 0) return;
    const uint64_t v = (uint64_t(value) >> b.upshift) & ((uint64_t(1) << b.size) - 1);
    for (int i = 0; i < b.size; ++i) {
        const int bit = b.start + i;
        if ((v >> i) & 1) px[bit / 8] |= uint8_t(1u << (bit % 8));
    }
}

// Where the SDK (ouster_core parsing.cpp) puts each field of the FW 3.x profiles.
struct SdkBits {
    Bits range, flags, refl, signal, nir, range2, flags2, refl2, signal2;
};
inline SdkBits sdk_bits(LidarProfile p) {
    switch (p) {
        case LidarProfile::FIVE_WORD_PIXEL:
            return {{0, 19},  {19, 5}, {24, 8}, {64, 16}, {96, 16},
                    {32, 19}, {51, 5}, {56, 8}, {80, 16}};
        case LidarProfile::FUSA_RNG15_RFL8_NIR8_DUAL:
        case LidarProfile::RNG15_RFL8_NIR8_DUAL:
            return {{0, 15, 3},  {15, 1}, {16, 8}, {}, {24, 8, 4},
                    {32, 15, 3}, {47, 1}, {48, 8}, {}};
        case LidarProfile::RNG15_RFL8_NIR8_ZONE16:
            return {{0, 15, 3}, {15, 1}, {16, 8}, {}, {24, 8, 4}, {}, {}, {}, {}};
        case LidarProfile::RNG19_RFL8_SIG16_NIR16_ZONE16:
            return {{0, 19}, {19, 5}, {32, 8}, {48, 16}, {64, 16}, {}, {}, {}, {}};
        case LidarProfile::RNG15_RFL8_WIN8:
            return {{0, 15, 3}, {15, 1}, {16, 8}, {}, {}, {}, {}, {}, {}};
        case LidarProfile::RNG19_RFL8_SIG16_ZONE16_DUAL:
            return {{0, 19}, {19, 5}, {24, 8}, {64, 16}, {}, {32, 19}, {51, 5}, {56, 8}, {80, 16}};
        case LidarProfile::RNG19_RFL8_SIG16_NIR16_RGB16:
            return {{0, 19}, {19, 5}, {24, 8}, {32, 16}, {48, 16}, {}, {}, {}, {}};
        case LidarProfile::RNG19_RFL8_SIG16_NIR16_RGB16_DUAL:
            return {{0, 19},  {19, 5}, {24, 8}, {64, 16}, {96, 16},
                    {32, 19}, {51, 5}, {56, 8}, {80, 16}};
        default:
            return {};
    }
}

struct PacketSpec {
    uint16_t frame_id = 0;
    int first_col = 0;  // measurement id of column 0
    uint32_t init_id = 0x123456;
    uint32_t status = 1;                  // every column's status
    uint64_t timestamp0 = 1000000000ull;  // start of frame 0 (frames 100 ms apart, 10 Hz)
    int64_t frame_seq = -1;               // frame count since frame 0; -1: frame_id (no wrap)
    bool with_crc = false;
};

// Column timestamp as a 10 Hz sensor of the format's width sends it.
inline uint64_t column_time(const PacketFormat& pf, const PacketSpec& s, int m) {
    const int64_t seq = s.frame_seq >= 0 ? s.frame_seq : int64_t(s.frame_id);
    const uint64_t w = uint64_t(pf.columns_per_frame > 0 ? pf.columns_per_frame : 1024);
    return s.timestamp0 + uint64_t(seq) * 100000000ull + uint64_t(m) * 100000000ull / w;
}

inline std::vector<uint8_t> build_packet(const PacketFormat& pf, const PacketSpec& s) {
    std::vector<uint8_t> b(pf.lidar_packet_size, 0);
    const bool legacy = pf.profile == LidarProfile::Legacy;
    const uint64_t sn = 992137000142ull;
    if (!legacy && pf.header == persontrack::ouster::HeaderType::Fusa) {
        store<uint32_t>(&b[0], 1u | (s.init_id << 8));  // u8 type, u24 init_id
        store<uint32_t>(&b[4], s.frame_id);
        std::memcpy(&b[11], &sn, 5);
    } else if (!legacy) {
        store<uint16_t>(&b[0], 1);
        store<uint16_t>(&b[2], s.frame_id);
        store<uint32_t>(&b[4], s.init_id & 0xffffff);
        std::memcpy(&b[7], &sn, 5);
    }
    for (int i = 0; i < pf.columns_per_packet; ++i) {
        uint8_t* col = &b[pf.packet_header_size + size_t(i) * pf.col_size];
        const int m = s.first_col + i;
        store<uint64_t>(col, column_time(pf, s, m));
        store<uint16_t>(col + 8, uint16_t(m));
        if (legacy) {
            store<uint16_t>(col + 10, s.frame_id);
            const int w = pf.columns_per_frame > 0 ? pf.columns_per_frame : 1024;
            store<uint32_t>(col + 12, uint32_t(uint64_t(m) * 90112 / uint64_t(w)));
            store<uint32_t>(col + pf.col_size - 4, s.status ? 0xffffffffu : 0u);
        } else {
            store<uint16_t>(col + 10, uint16_t(s.status));
        }
        for (int r = 0; r < pf.pixels_per_column; ++r) {
            uint8_t* p = col + pf.col_header_size + size_t(r) * pf.channel_data_size;
            const uint32_t range = test_range(s.frame_id, r, m);
            switch (pf.profile) {
                case LidarProfile::Legacy:
                    store<uint32_t>(p, range);
                    p[4] = test_refl(r, m);
                    store<uint16_t>(p + 6, test_signal(r, m));
                    store<uint16_t>(p + 8, test_nir(r, m));
                    break;
                case LidarProfile::RNG19_RFL8_SIG16_NIR16:
                    store<uint32_t>(p, range);
                    p[4] = test_refl(r, m);
                    store<uint16_t>(p + 6, test_signal(r, m));
                    store<uint16_t>(p + 8, test_nir(r, m));
                    break;
                case LidarProfile::RNG15_RFL8_NIR8:
                    store<uint16_t>(p, uint16_t(range >> 3));
                    p[2] = test_refl(r, m);
                    p[3] = uint8_t(test_nir(r, m) >> 4);
                    break;
                case LidarProfile::RNG19_RFL8_SIG16_NIR16_DUAL:
                    store<uint32_t>(p, range);
                    p[3] = test_refl(r, m);
                    store<uint32_t>(p + 4, range / 2);
                    p[7] = uint8_t(test_refl(r, m) + 1);
                    store<uint16_t>(p + 8, test_signal(r, m));
                    store<uint16_t>(p + 10, uint16_t(test_signal(r, m) + 1));
                    store<uint16_t>(p + 12, test_nir(r, m));
                    break;
                default: {  // FW 3.x profiles: second return as the DUAL case above
                    const SdkBits f = sdk_bits(pf.profile);
                    put_bits(p, f.range, range);
                    put_bits(p, f.refl, test_refl(r, m));
                    put_bits(p, f.signal, test_signal(r, m));
                    put_bits(p, f.nir, test_nir(r, m));
                    put_bits(p, f.range2, (range / 2) & ~7u);
                    put_bits(p, f.refl2, uint8_t(test_refl(r, m) + 1));
                    put_bits(p, f.signal2, uint16_t(test_signal(r, m) + 1));
                }
            }
        }
    }
    if (s.with_crc && !legacy) {
        const uint64_t crc = persontrack::ouster::crc64(b.data(), b.size() - 8);
        store<uint64_t>(&b[b.size() - 8], crc);
    }
    return b;
}

}  // namespace pt_test
