// Reads UDP datagrams from a classic pcap file (Ethernet, Linux SLL, raw IP), reassembling IPv4
// fragments with bounded memory.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "persontrack/io/udp_datagram.h"

namespace persontrack::io {

struct PcapError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct PcapCounters {
    uint64_t frames = 0;              // link-layer records read
    uint64_t ipv4_fragments = 0;      // fragments seen
    uint64_t reassembled = 0;         // datagrams rebuilt from fragments
    uint64_t reassembly_dropped = 0;  // incomplete/expired/over-budget fragment sets
    uint64_t non_udp = 0;             // records that are not UDP over IPv4
    uint64_t malformed = 0;           // truncated or inconsistent headers
    bool truncated_file = false;      // last record cut short
    // File offset where the last whole record ends (classic pcap; 0 for pcapng): with
    // truncated_file, the byte at which the capture is cut.
    uint64_t whole_bytes = 0;
    std::string error;  // libpcap's message when reading stopped early
};

class PcapReader {
public:
    // Throws PcapError naming the file for a missing, empty or non-pcap file.
    explicit PcapReader(const std::string& path);
    ~PcapReader();
    PcapReader(const PcapReader&) = delete;
    PcapReader& operator=(const PcapReader&) = delete;

    // Next complete UDP datagram; false at end of file.
    bool next(UdpDatagram& out);
    const PcapCounters& counters() const;
    std::string link_type() const;  // libpcap's name, e.g. "EN10MB", "LINUX_SLL", "RAW"

private:
    struct State;
    std::unique_ptr<State> state_;
};

}  // namespace persontrack::io
