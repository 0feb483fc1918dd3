// IPv4 fragment reassembly with bounded memory and a timeout in capture time (RFC 815 style:
// a coverage map per datagram, completed when every 8-byte block up to the last fragment is in).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace persontrack::io {

struct Ipv4Fragment {
    uint32_t src_ip = 0;
    uint32_t dst_ip = 0;
    uint16_t id = 0;
    uint8_t protocol = 0;
    size_t offset = 0;  // bytes into the original IP payload
    bool more_fragments = false;
    const uint8_t* data = nullptr;
    size_t size = 0;
    uint64_t time_ns = 0;  // capture time, for expiry
};

struct ReassemblyLimits {
    size_t max_bytes = 4u << 20;          // buffered payload across all open datagrams
    size_t max_datagrams = 64;            // open datagrams at once
    uint64_t timeout_ns = 1000000000ull;  // an incomplete datagram older than this is dropped
};

class Ipv4Reassembler {
public:
    explicit Ipv4Reassembler(ReassemblyLimits limits = {});

    // Adds a fragment; true when it completed a datagram, whose IP payload is then in out.
    // False for a fragment that is inconsistent (counted in malformed()) or that only buffers.
    bool add(const Ipv4Fragment& fragment, std::vector<uint8_t>& out);
    // Drops every open datagram (end of input); they count as dropped.
    void clear();

    uint64_t dropped() const { return dropped_; }      // expired, evicted or left at clear()
    uint64_t malformed() const { return malformed_; }  // fragments that could not fit
    size_t open_datagrams() const { return sets_.size(); }
    size_t buffered_bytes() const { return bytes_; }

private:
    struct Set {
        uint32_t src_ip, dst_ip;
        uint16_t id;
        uint8_t protocol;
        uint64_t first_ns;
        size_t total = 0;  // payload size, known once the last fragment arrived
        size_t covered_blocks = 0;
        std::vector<uint8_t> data;
        std::vector<uint8_t> blocks;  // one flag per 8-byte block
    };
    void drop(size_t index);     // forget a datagram
    void discard(size_t index);  // drop and count it as dropped
    void expire(uint64_t now_ns);
    size_t find_or_open(const Ipv4Fragment& f);
    bool consistent_end(Set& s, const Ipv4Fragment& f, size_t end) const;
    bool make_room(size_t& index, size_t end);

    ReassemblyLimits limits_;
    std::vector<Set> sets_;
    size_t bytes_ = 0;
    uint64_t dropped_ = 0;
    uint64_t malformed_ = 0;
};

}  // namespace persontrack::io
