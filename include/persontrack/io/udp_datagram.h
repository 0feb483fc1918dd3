// One UDP payload with its addressing, as read from a capture or a socket.
#pragma once

#include <cstdint>
#include <vector>

namespace persontrack::io {

struct UdpDatagram {
    uint64_t timestamp_ns = 0;  // capture (host) time
    uint32_t src_ip = 0;        // IPv4, host byte order
    uint32_t dst_ip = 0;
    uint16_t src_port = 0;
    uint16_t dst_port = 0;
    std::vector<uint8_t> payload;
};

}  // namespace persontrack::io
