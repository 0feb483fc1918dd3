// Writes UDP datagrams as Ethernet/IPv4 frames to a classic pcap file, fragmenting at an MTU
// like a real capture of an Ouster sensor.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "persontrack/io/udp_datagram.h"

namespace persontrack::io {

class PcapWriter {
public:
    // Throws PcapError when the file cannot be created.
    explicit PcapWriter(const std::string& path, int mtu = 1500);
    ~PcapWriter();
    PcapWriter(const PcapWriter&) = delete;
    PcapWriter& operator=(const PcapWriter&) = delete;

    void write(const UdpDatagram& datagram);
    void close();

private:
    std::FILE* file_ = nullptr;
    int mtu_;
    uint16_t ip_id_ = 0;
};

}  // namespace persontrack::io
