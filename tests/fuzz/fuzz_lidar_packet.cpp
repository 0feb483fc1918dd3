// libFuzzer: arbitrary bytes as lidar packets of every profile, through the accessors and batcher.
#include <cstddef>
#include <cstdint>

#include "persontrack/ouster/scan_batcher.h"

using namespace persontrack::ouster;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 2) return 0;
    // The first byte picks the sensor so one corpus covers every layout.
    const LidarProfile profiles[] = {LidarProfile::Legacy, LidarProfile::RNG19_RFL8_SIG16_NIR16,
                                     LidarProfile::RNG15_RFL8_NIR8,
                                     LidarProfile::RNG19_RFL8_SIG16_NIR16_DUAL};
    const int heights[] = {16, 32, 64, 128};
    SensorInfo info;
    info.udp_profile_lidar = profiles[data[0] & 3];
    info.pixels_per_column = heights[(data[0] >> 2) & 3];
    // Narrow frames: the packet layout depends on profile and height only, and zero-filling a
    // 128x1024 scan per input held the target at ~60 exec/s; ids past the width stay covered.
    info.columns_per_frame = (data[0] & 0x10) ? 32 : 64;
    info.columns_per_packet = 16;
    info.pixel_shift_by_row.assign(size_t(info.pixels_per_column), 0);
    ScanBatcher batcher(info);
    const PacketFormat& pf = batcher.format();
    data += 1, size -= 1;

    LidarScan out;
    // Feed the input as one packet, and as a packet-sized window repeated over a padded copy
    // so that both the size check and the column decoding see arbitrary bytes.
    batcher.add(data, size, out);
    std::vector<uint8_t> pk(pf.lidar_packet_size, 0);
    for (size_t i = 0; i < pk.size() && size; ++i) pk[i] = data[i % size];
    for (int rep = 0; rep < 3; ++rep) {
        batcher.add(pk.data(), pk.size(), out);
        if (pk.size() > 2) pk[2] = uint8_t(pk[2] + 1);  // next frame id (non-legacy)
    }
    while (batcher.flush(out)) {
    }
    read_packet_header(pf, pk.data());
    packet_crc_ok(pf, pk.data(), pk.size());
    return 0;
}
