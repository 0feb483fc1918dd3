// libFuzzer: arbitrary bytes into the IMU packet parser, and the write/parse round trip.
#include <cstring>

#include "persontrack/ouster/imu_packet.h"

using namespace persontrack::ouster;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const auto s = parse_imu_packet(data, size);
    if (!s) return 0;
    uint8_t back[kImuPacketSize];
    write_imu_packet(*s, back);
    if (std::memcmp(back, data, kImuPacketSize) != 0) __builtin_trap();  // must be lossless
    return 0;
}
