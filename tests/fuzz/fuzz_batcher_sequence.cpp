// libFuzzer: the scan batcher fed a packet SEQUENCE the fuzzer chooses (loss, reorder,
// duplicates, restarts, frame jumps, corrupt and wrong-size packets), then clean frames: the
// batcher must never crash, emit well-formed scans, and assemble the clean frames that follow.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "../ouster/packet_builder.h"
#include "persontrack/ouster/scan_batcher.h"

using namespace persontrack::ouster;

namespace {

// Every emitted scan has the sensor's shape and counts no more columns than it has.
void check_scan(const LidarScan& s, const PacketFormat& pf) {
    if (s.w != pf.columns_per_frame || s.h != pf.pixels_per_column ||
        s.range.size() != size_t(s.w) * size_t(s.h) || s.timestamp.size() != size_t(s.w) ||
        s.valid_columns > s.w)
        __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 1) return 0;
    const LidarProfile profiles[] = {LidarProfile::Legacy, LidarProfile::RNG19_RFL8_SIG16_NIR16,
                                     LidarProfile::RNG15_RFL8_NIR8,
                                     LidarProfile::RNG19_RFL8_SIG16_NIR16_DUAL};
    SensorInfo info;
    info.udp_profile_lidar = profiles[data[0] & 3];
    // Small packets and frames keep each run fast (4x fewer bytes to build, check and decode than
    // 16-column packets); the batcher's logic is the same for any size the metadata allows, and
    // fuzz_lidar_packet covers the 16-column layouts.
    info.pixels_per_column = 16;
    info.columns_per_frame = 32;  // 8 packets a frame: ops reach many frames, recovery is cheap
    info.columns_per_packet = 4;
    info.pixel_shift_by_row.assign(16, 0);
    const bool crc = (data[0] & 4) != 0;
    ScanBatcher batcher(info);
    const PacketFormat& pf = batcher.format();
    const int per_frame = pf.columns_per_frame / pf.columns_per_packet;
    ++data, --size;

    pt_test::PacketSpec spec;
    spec.with_crc = crc;
    int next = 0;  // packet index within the frame
    LidarScan out;
    std::vector<uint8_t> last = pt_test::build_packet(pf, spec);
    auto feed = [&](const std::vector<uint8_t>& p, size_t n) {
        if (batcher.add(p.data(), n, out)) check_scan(out, pf);
    };
    auto skip = [&] {  // the cursor moves on: the next packet in sensor order
        if (++next == per_frame) next = 0, ++spec.frame_id;
    };
    auto advance = [&] {
        spec.first_col = next * pf.columns_per_packet;
        last = pt_test::build_packet(pf, spec);
        skip();
    };
    for (size_t i = 0; i + 2 < size && i < 3 * 256; i += 3) {
        const uint8_t op = data[i], a = data[i + 1], b = data[i + 2];
        switch (op & 7) {
            case 0:  // in order
                advance();
                feed(last, last.size());
                break;
            case 1: {  // a packet of any frame / position (reorder, stale, far ahead)
                pt_test::PacketSpec s = spec;
                s.frame_id = uint16_t(spec.frame_id + int8_t(a));
                s.first_col = (b % per_frame) * pf.columns_per_packet;
                feed(pt_test::build_packet(pf, s), pf.lidar_packet_size);
                break;
            }
            case 2:  // duplicate
                feed(last, last.size());
                break;
            case 3:  // loss of a run of packets
                for (int k = 0; k <= a % 64; ++k) skip();
                break;
            case 4:  // sensor restart: new init_id, frame ids start over
                spec.init_id = (uint32_t(a) << 8 | b) & 0xffffff;
                spec.frame_id = 0;
                next = 0;
                break;
            case 5: {  // one corrupt byte
                advance();
                std::vector<uint8_t> p = last;
                p[(size_t(a) << 8 | b) % p.size()] ^= uint8_t(a | 1);
                feed(p, p.size());
                break;
            }
            case 6: {  // truncated or oversized
                std::vector<uint8_t> p = last;
                p.resize(p.size() + 16, 0);
                feed(p, (size_t(a) << 8 | b) % p.size());
                break;
            }
            case 7:  // silence: frame ids move on while nothing arrives
                spec.frame_id = uint16_t(spec.frame_id + (uint16_t(a) << 8 | b));
                next = 0;
                break;
        }
    }
    // Recovery, in two steps so that it is a restart whatever the ops left behind: one frame
    // with another init_id far ahead, then three frames with a third init_id far behind it
    // (LEGACY packets carry no init_id: there the frame id reset alone says "restart").
    auto clean_frames = [&](int n) {
        next = 0;
        for (int k = 0; k < n * per_frame; ++k) {
            advance();
            feed(last, last.size());
        }
    };
    spec.init_id ^= 0x800000;
    spec.frame_id = uint16_t(spec.frame_id + 300);
    clean_frames(1);
    spec.init_id ^= 0x400000;
    spec.frame_id = uint16_t(spec.frame_id - 1000);
    const uint64_t complete0 = batcher.counters().complete_scans;
    clean_frames(3);
    while (batcher.flush(out)) check_scan(out, pf);
    if (batcher.counters().complete_scans < complete0 + 3) __builtin_trap();
    return 0;
}
