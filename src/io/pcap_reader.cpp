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

bool PcapReader::next(UdpDatagram& out) {
    State& s = *state_;
    PcapCounters& c = s.counters;
    while (!s.done) {
        pcap_pkthdr* hdr = nullptr;
        const u_char* data = nullptr;
        const int rc = pcap_next_ex(s.pcap, &hdr, &data);
        if (rc != 1) {
            if (rc == -1) {
                c.truncated_file = true;
                c.error = pcap_geterr(s.pcap);
            }
            s.done = true;
            s.reassembler.clear();
            c.reassembly_dropped = s.reassembler.dropped();
            return false;
        }
        ++c.frames;
        if (s.classic) c.whole_bytes += 16 + hdr->caplen;
        if (hdr->caplen < hdr->len) {  // cut by the snapshot length: the payload is incomplete
            ++c.malformed;
            continue;
        }
        size_t n = 0;
        const uint8_t* ip = s.ip_start(data, hdr->caplen, n);
        if (!ip) {
            ++c.non_udp;
            continue;
        }
        if (n < 20 || (ip[0] >> 4) != 4) {
            ++c.malformed;
            continue;
        }
        const size_t ihl = size_t(ip[0] & 0x0f) * 4;
        const size_t total = be16(ip + 2);
        if (ihl < 20 || total < ihl || total > n) {
            ++c.malformed;
            continue;
        }
        if (ip[9] != 17) {
            ++c.non_udp;
            continue;
        }
        const uint16_t frag = be16(ip + 6);
        const bool more = frag & 0x2000;
        const size_t frag_off = size_t(frag & 0x1fff) * 8;
        const uint32_t src = be32(ip + 12), dst = be32(ip + 16);
        const uint64_t ts = uint64_t(hdr->ts.tv_sec) * 1000000000ull + uint64_t(hdr->ts.tv_usec);
        const uint8_t* udp = ip + ihl;
        size_t udp_len = total - ihl;
        if (more || frag_off != 0) {
            ++c.ipv4_fragments;
            Ipv4Fragment f;
            f.src_ip = src;
            f.dst_ip = dst;
            f.id = be16(ip + 4);
            f.protocol = ip[9];
            f.offset = frag_off;
            f.more_fragments = more;
            f.data = udp;
            f.size = udp_len;
            f.time_ns = ts;
            const uint64_t bad_before = s.reassembler.malformed();
            const bool whole = s.reassembler.add(f, s.whole);
            c.malformed += s.reassembler.malformed() - bad_before;
            c.reassembly_dropped = s.reassembler.dropped();
            if (!whole) continue;
            ++c.reassembled;
            udp = s.whole.data();
            udp_len = s.whole.size();
        }
        if (udp_len < 8) {
            ++c.malformed;
            continue;
        }
        const size_t len = be16(udp + 4);
        if (len < 8 || len > udp_len) {
            ++c.malformed;
            continue;
        }
        out.timestamp_ns = ts;
        out.src_ip = src;
        out.dst_ip = dst;
        out.src_port = be16(udp);
        out.dst_port = be16(udp + 2);
        out.payload.assign(udp + 8, udp + len);
        return true;
    }
    return false;
}

}  // namespace persontrack::io
