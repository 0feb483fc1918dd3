// Classic pcap writer: Ethernet/IPv4/UDP records, IPv4-fragmented above the MTU like a real
// capture.
#include "persontrack/io/pcap_writer.h"

#include <algorithm>
#include <cstring>
#include <vector>

#include "persontrack/io/pcap_reader.h"

namespace persontrack::io {

namespace {

constexpr uint32_t kDefaultSrcIp = 0xA9FE0002;  // 169.254.0.2, a sensor's link-local address
constexpr uint32_t kDefaultDstIp = 0xA9FE0001;  // 169.254.0.1

void put16be(uint8_t* p, uint16_t v) {
    p[0] = uint8_t(v >> 8);
    p[1] = uint8_t(v);
}
void put32be(uint8_t* p, uint32_t v) {
    put16be(p, uint16_t(v >> 16));
    put16be(p + 2, uint16_t(v));
}
void put32le(uint8_t* p, uint32_t v) { std::memcpy(p, &v, 4); }

uint16_t ip_checksum(const uint8_t* p, size_t n) {
    uint32_t sum = 0;
    for (size_t i = 0; i + 1 < n; i += 2) sum += uint32_t(p[i]) << 8 | p[i + 1];
    while (sum >> 16) sum = (sum & 0xffff) + (sum >> 16);
    return uint16_t(~sum);
}

}  // namespace

PcapWriter::PcapWriter(const std::string& path, int mtu) : mtu_(mtu < 68 ? 68 : mtu) {
    file_ = std::fopen(path.c_str(), "wb");
    if (!file_) throw PcapError(path + ": cannot create pcap file");
    uint8_t hdr[24] = {};
    put32le(hdr, 0xa1b2c3d4);
    hdr[4] = 2;  // version 2.4
    hdr[6] = 4;
    put32le(hdr + 16, 65535);  // snaplen
    put32le(hdr + 20, 1);      // LINKTYPE_ETHERNET
    std::fwrite(hdr, 1, sizeof hdr, file_);
}

PcapWriter::~PcapWriter() { close(); }

void PcapWriter::close() {
    if (file_) std::fclose(file_);
    file_ = nullptr;
}

void PcapWriter::write(const UdpDatagram& d) {
    if (!file_) return;
    if (d.payload.size() > 65507)
        throw PcapError("UDP payload of " + std::to_string(d.payload.size()) +
                        " bytes does not fit an IPv4 datagram");
    const uint32_t src = d.src_ip ? d.src_ip : kDefaultSrcIp;
    const uint32_t dst = d.dst_ip ? d.dst_ip : kDefaultDstIp;

    // The IP payload: UDP header + data (UDP checksum 0 = not computed, legal over IPv4).
    std::vector<uint8_t> ip_payload(8 + d.payload.size());
    put16be(&ip_payload[0], d.src_port);
    put16be(&ip_payload[2], d.dst_port);
    put16be(&ip_payload[4], uint16_t(ip_payload.size()));
    if (!d.payload.empty()) std::memcpy(&ip_payload[8], d.payload.data(), d.payload.size());

    const size_t max_frag = size_t(mtu_ - 20) & ~size_t(7);  // fragment offsets count 8-byte units
    const uint16_t id = ip_id_++;
    const uint32_t ts_sec = uint32_t(d.timestamp_ns / 1000000000ull);
    const uint32_t ts_usec = uint32_t(d.timestamp_ns % 1000000000ull / 1000ull);
    uint8_t frame[14 + 20 + 65536];
    for (size_t off = 0; off < ip_payload.size();) {
        const size_t len = std::min(max_frag, ip_payload.size() - off);
        const bool more = off + len < ip_payload.size();
        uint8_t* eth = frame;
        const uint8_t dst_mac[6] = {0x02, 0x00, 0x00, 0x00, 0x00, 0x01};
        const uint8_t src_mac[6] = {0xbc, 0x0f, 0xa7, 0x00, 0x00, 0x02};  // Ouster's OUI
        std::memcpy(eth, dst_mac, 6);
        std::memcpy(eth + 6, src_mac, 6);
        put16be(eth + 12, 0x0800);
        uint8_t* ip = eth + 14;
        ip[0] = 0x45;
        ip[1] = 0;
        put16be(ip + 2, uint16_t(20 + len));
        put16be(ip + 4, id);
        put16be(ip + 6, uint16_t((more ? 0x2000 : 0) | (off / 8)));
        ip[8] = 64;  // TTL
        ip[9] = 17;  // UDP
        put16be(ip + 10, 0);
        put32be(ip + 12, src);
        put32be(ip + 16, dst);
        put16be(ip + 10, ip_checksum(ip, 20));
        std::memcpy(ip + 20, ip_payload.data() + off, len);

        const uint32_t caplen = uint32_t(14 + 20 + len);
        uint8_t rec[16];
        put32le(rec, ts_sec);
        put32le(rec + 4, ts_usec);
        put32le(rec + 8, caplen);
        put32le(rec + 12, caplen);
        std::fwrite(rec, 1, sizeof rec, file_);
        std::fwrite(frame, 1, caplen, file_);
        off += len;
    }
}

}  // namespace persontrack::io
