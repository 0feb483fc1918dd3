// pcap -> UDP datagrams via libpcap: link layers Ethernet (with VLAN tags), Linux SLL/SLL2, raw IP
// and BSD loopback; IPv4 fragments reassembled with bounded memory.
#include "persontrack/io/pcap_reader.h"

#include <pcap/pcap.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "persontrack/io/ipv4_reassembler.h"

namespace persontrack::io {

namespace {

uint16_t be16(const uint8_t* p) { return uint16_t(p[0] << 8 | p[1]); }
uint32_t be32(const uint8_t* p) { return uint32_t(be16(p)) << 16 | be16(p + 2); }

constexpr uint16_t kEtherIpv4 = 0x0800;

// Classic pcap (24-byte file header, 16-byte record headers), in either byte order and timestamp
// precision; pcapng and others have other block layouts.
bool classic_pcap(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    uint8_t m[4] = {0, 0, 0, 0};
    f.read(reinterpret_cast<char*>(m), 4);
    const uint32_t magic = be32(m);
    return magic == 0xa1b2c3d4 || magic == 0xd4c3b2a1 || magic == 0xa1b23c4d || magic == 0x4d3cb2a1;
}

// The fields of an IPv4 header carrying UDP that the reader uses.
struct Ipv4Packet {
    uint32_t src = 0, dst = 0;
    uint16_t id = 0;
    bool more_fragments = false;
    size_t fragment_offset = 0;  // bytes
    const uint8_t* payload = nullptr;
    size_t payload_size = 0;
    bool fragment() const { return more_fragments || fragment_offset != 0; }
};

enum class IpVerdict { Udp, Malformed, NotUdp };

IpVerdict parse_ipv4(const uint8_t* ip, size_t n, Ipv4Packet& p) {
    if (n < 20 || (ip[0] >> 4) != 4) return IpVerdict::Malformed;
    const size_t ihl = size_t(ip[0] & 0x0f) * 4;
    const size_t total = be16(ip + 2);
    if (ihl < 20 || total < ihl || total > n) return IpVerdict::Malformed;
    if (ip[9] != 17) return IpVerdict::NotUdp;
    const uint16_t frag = be16(ip + 6);
    p.more_fragments = frag & 0x2000;
    p.fragment_offset = size_t(frag & 0x1fff) * 8;
    p.id = be16(ip + 4);
    p.src = be32(ip + 12);
    p.dst = be32(ip + 16);
    p.payload = ip + ihl;
    p.payload_size = total - ihl;
    return IpVerdict::Udp;
}

// The UDP header and payload into out (with the IP addresses); false when malformed.
bool read_udp(const uint8_t* udp, size_t size, const Ipv4Packet& ip, UdpDatagram& out) {
    if (size < 8) return false;
    const size_t len = be16(udp + 4);
    if (len < 8 || len > size) return false;
    out.src_ip = ip.src;
    out.dst_ip = ip.dst;
    out.src_port = be16(udp);
    out.dst_port = be16(udp + 2);
    out.payload.assign(udp + 8, udp + len);
    return true;
}

}  // namespace

struct PcapReader::State {
    pcap_t* pcap = nullptr;
    int linktype = 0;
    std::string path;
    PcapCounters counters;
    Ipv4Reassembler reassembler;
    std::vector<uint8_t> whole;  // a reassembled IP payload
    bool done = false;
    bool classic = false;  // whole_bytes can be counted

    bool read_frame(pcap_pkthdr*& hdr, const u_char*& data);
    bool reassemble(const Ipv4Packet& p, uint64_t time_ns);

    // Finds the IPv4 header in a link-layer frame; nullptr when it is not IPv4.
    const uint8_t* ip_start(const uint8_t* d, size_t n, size_t& left) const {
        size_t off = 0;
        uint16_t type = 0;
        switch (linktype) {
            case DLT_EN10MB:
                if (n < 14) return nullptr;
                type = be16(d + 12);
                off = 14;
                while ((type == 0x8100 || type == 0x88a8) && n >= off + 4) {  // VLAN tags
                    type = be16(d + off + 2);
                    off += 4;
                }
                break;
            case DLT_LINUX_SLL:
                if (n < 16) return nullptr;
                type = be16(d + 14);
                off = 16;
                break;
#ifdef DLT_LINUX_SLL2
            case DLT_LINUX_SLL2:
                if (n < 20) return nullptr;
                type = be16(d);
                off = 20;
                break;
#endif
            case DLT_RAW:
#ifdef DLT_IPV4
            case DLT_IPV4:
#endif
                type = (n > 0 && (d[0] >> 4) == 4) ? kEtherIpv4 : 0;
                break;
            case DLT_NULL:
            case DLT_LOOP: {
                if (n < 4) return nullptr;
                uint32_t fam;
                std::memcpy(&fam, d, 4);
                const bool v4 = fam == 2 || be32(d) == 2;  // AF_INET in host or network order
                type = v4 ? kEtherIpv4 : 0;
                off = 4;
                break;
            }
            default:
                return nullptr;
        }
        if (type != kEtherIpv4 || off > n) return nullptr;
        left = n - off;
        return d + off;
    }
};

PcapReader::PcapReader(const std::string& path) : state_(std::make_unique<State>()) {
    state_->path = path;
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw PcapError(path + ": no such file");
    if (std::filesystem::is_directory(path, ec)) throw PcapError(path + ": is a directory");
    if (std::filesystem::file_size(path, ec) == 0 && !ec)
        throw PcapError(path + ": empty file (0 bytes), not a pcap capture");
    char err[PCAP_ERRBUF_SIZE] = {0};
    state_->pcap =
        pcap_open_offline_with_tstamp_precision(path.c_str(), PCAP_TSTAMP_PRECISION_NANO, err);
    if (!state_->pcap) throw PcapError(path + ": not a readable pcap file (" + err + ")");
    state_->linktype = pcap_datalink(state_->pcap);
    state_->classic = classic_pcap(path);
    if (state_->classic) state_->counters.whole_bytes = 24;
}

PcapReader::~PcapReader() {
    if (state_ && state_->pcap) pcap_close(state_->pcap);
}

const PcapCounters& PcapReader::counters() const { return state_->counters; }

std::string PcapReader::link_type() const {
    const char* name = pcap_datalink_val_to_name(state_->linktype);
    return name ? name : std::to_string(state_->linktype);
}

// The next frame of the file; false at its end (a read error marks the file truncated).
bool PcapReader::State::read_frame(pcap_pkthdr*& hdr, const u_char*& data) {
    const int rc = pcap_next_ex(pcap, &hdr, &data);
    if (rc == 1) return true;
    if (rc == -1) {
        counters.truncated_file = true;
        counters.error = pcap_geterr(pcap);
    }
    done = true;
    reassembler.clear();
    counters.reassembly_dropped = reassembler.dropped();
    return false;
}

// Adds a fragment; true with the whole UDP datagram in `whole` once its last piece is in.
bool PcapReader::State::reassemble(const Ipv4Packet& p, uint64_t time_ns) {
    ++counters.ipv4_fragments;
    Ipv4Fragment f;
    f.src_ip = p.src;
    f.dst_ip = p.dst;
    f.id = p.id;
    f.protocol = 17;
    f.offset = p.fragment_offset;
    f.more_fragments = p.more_fragments;
    f.data = p.payload;
    f.size = p.payload_size;
    f.time_ns = time_ns;
    const uint64_t bad_before = reassembler.malformed();
    const bool complete = reassembler.add(f, whole);
    counters.malformed += reassembler.malformed() - bad_before;
    counters.reassembly_dropped = reassembler.dropped();
    if (complete) ++counters.reassembled;
    return complete;
}

bool PcapReader::next(UdpDatagram& out) {
    State& s = *state_;
    PcapCounters& c = s.counters;
    pcap_pkthdr* hdr = nullptr;
    const u_char* data = nullptr;
    while (!s.done && s.read_frame(hdr, data)) {
        ++c.frames;
        if (s.classic) c.whole_bytes += 16 + hdr->caplen;
        if (hdr->caplen < hdr->len) {  // cut by the snapshot length: the payload is incomplete
            ++c.malformed;
            continue;
        }
        size_t n = 0;
        const uint8_t* ip = s.ip_start(data, hdr->caplen, n);
        Ipv4Packet p;
        const IpVerdict v = ip ? parse_ipv4(ip, n, p) : IpVerdict::NotUdp;
        if (v != IpVerdict::Udp) {
            ++(v == IpVerdict::NotUdp ? c.non_udp : c.malformed);
            continue;
        }
        const uint64_t ts = uint64_t(hdr->ts.tv_sec) * 1000000000ull + uint64_t(hdr->ts.tv_usec);
        const uint8_t* udp = p.payload;
        size_t udp_len = p.payload_size;
        if (p.fragment()) {
            if (!s.reassemble(p, ts)) continue;
            udp = s.whole.data();
            udp_len = s.whole.size();
        }
        if (!read_udp(udp, udp_len, p, out)) {
            ++c.malformed;
            continue;
        }
        out.timestamp_ns = ts;
        return true;
    }
    return false;
}

}  // namespace persontrack::io
