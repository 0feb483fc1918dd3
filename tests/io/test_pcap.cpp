// pcap reading and writing: fragmentation round trips, link layers, reassembly limits, bad files.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstring>
#include <fstream>
#include <random>

#include "persontrack/io/ipv4_reassembler.h"
#include "persontrack/io/pcap_reader.h"
#include "persontrack/io/pcap_writer.h"
#include "support/paths.h"

using namespace persontrack::io;

namespace {

std::vector<uint8_t> pattern(size_t n, uint8_t seed) {
    std::vector<uint8_t> v(n);
    for (size_t i = 0; i < n; ++i) v[i] = uint8_t(i * 31 + seed);
    return v;
}

std::vector<uint8_t> file_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::string& path, const std::vector<uint8_t>& b) {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
}

void put32(std::vector<uint8_t>& b, uint32_t v) {
    for (int i = 0; i < 4; ++i) b.push_back(uint8_t(v >> (8 * i)));
}

// A classic pcap with the given link type and raw records.
std::vector<uint8_t> pcap_file(uint32_t linktype,
                               const std::vector<std::vector<uint8_t>>& records) {
    std::vector<uint8_t> b;
    put32(b, 0xa1b2c3d4);
    b.push_back(2), b.push_back(0), b.push_back(4), b.push_back(0);
    put32(b, 0), put32(b, 0), put32(b, 65535), put32(b, linktype);
    uint32_t t = 0;
    for (const auto& r : records) {
        put32(b, 100), put32(b, t++), put32(b, uint32_t(r.size())), put32(b, uint32_t(r.size()));
        b.insert(b.end(), r.begin(), r.end());
    }
    return b;
}

// IPv4 + UDP bytes for one unfragmented datagram.
std::vector<uint8_t> ipv4_udp(uint16_t dport, const std::vector<uint8_t>& payload) {
    std::vector<uint8_t> ip(28 + payload.size(), 0);
    const size_t total = ip.size();
    ip[0] = 0x45;
    ip[2] = uint8_t(total >> 8), ip[3] = uint8_t(total);
    ip[8] = 64, ip[9] = 17;
    ip[12] = 10, ip[15] = 2, ip[16] = 10, ip[19] = 1;
    ip[20] = 0x1e, ip[21] = 0x61;  // sport 7777
    ip[22] = uint8_t(dport >> 8), ip[23] = uint8_t(dport);
    const size_t ulen = 8 + payload.size();
    ip[24] = uint8_t(ulen >> 8), ip[25] = uint8_t(ulen);
    std::memcpy(&ip[28], payload.data(), payload.size());
    return ip;
}

std::vector<UdpDatagram> read_all(const std::string& path, PcapCounters* c = nullptr) {
    PcapReader r(path);
    std::vector<UdpDatagram> out;
    UdpDatagram d;
    while (r.next(d)) out.push_back(d);
    if (c) *c = r.counters();
    return out;
}

}  // namespace

// Proves the writer fragments at the MTU like a real capture and the reader rebuilds every size,
// including the Ouster packet sizes and the IPv4 maximum.
TEST_CASE("pcap writer fragments and the reader reassembles") {
    const auto path = (pt_test::scratch_dir("pcap") / "roundtrip.pcap").string();
    const std::vector<size_t> sizes = {0, 48, 1472, 1473, 6464, 8448, 24832, 24896, 65507};
    {
        PcapWriter w(path);
        for (size_t i = 0; i < sizes.size(); ++i) {
            UdpDatagram d;
            d.timestamp_ns = 1700000000123456000ull + i * 1000;
            d.src_ip = 0x0a000002;
            d.dst_ip = 0x0a000001;
            d.src_port = 7502;
            d.dst_port = uint16_t(7502 + i);
            d.payload = pattern(sizes[i], uint8_t(i));
            w.write(d);
        }
    }
    PcapCounters c;
    const auto got = read_all(path, &c);
    REQUIRE(got.size() == sizes.size());
    for (size_t i = 0; i < sizes.size(); ++i) {
        INFO("size " << sizes[i]);
        CHECK(got[i].payload == pattern(sizes[i], uint8_t(i)));
        CHECK(got[i].dst_port == 7502 + i);
        CHECK(got[i].src_ip == 0x0a000002);
        CHECK(got[i].timestamp_ns == 1700000000123456000ull + i * 1000);
    }
    // 1472 bytes fit one 1500-byte frame, 1473 need two, 65507 need 45.
    size_t frags = 0;
    for (size_t s : sizes)
        if (s + 8 > 1480) frags += (s + 8 + 1479) / 1480;
    CHECK(c.ipv4_fragments == frags);
    CHECK(c.reassembled == 6);
    CHECK(c.malformed == 0);
    CHECK(c.reassembly_dropped == 0);
    // No frame on the wire exceeds the MTU (plus the 14-byte Ethernet header).
    const auto bytes = file_bytes(path);
    for (size_t off = 24; off + 16 <= bytes.size();) {
        uint32_t caplen;
        std::memcpy(&caplen, &bytes[off + 8], 4);
        CHECK(caplen <= 1514);
        off += 16 + caplen;
    }
}

// Proves reassembly does not depend on fragment order (reversed and shuffled), and that
// duplicated fragments do not break it.
TEST_CASE("fragments in any order reassemble") {
    std::mt19937 rng(3);
    const auto payload = pattern(24896 + 8, 9);  // the UDP header and data of a datagram
    for (int trial = 0; trial < 50; ++trial) {
        Ipv4Reassembler r;
        std::vector<size_t> offsets;
        for (size_t off = 0; off < payload.size(); off += 1480) offsets.push_back(off);
        std::shuffle(offsets.begin(), offsets.end(), rng);
        if (trial % 5 == 0) offsets.insert(offsets.begin() + 2, offsets[0]);  // a duplicate
        std::vector<uint8_t> out;
        int done = 0;
        for (size_t off : offsets) {
            Ipv4Fragment f;
            f.id = 77;
            f.protocol = 17;
            f.offset = off;
            f.size = std::min<size_t>(1480, payload.size() - off);
            f.more_fragments = off + f.size < payload.size();
            f.data = payload.data() + off;
            if (r.add(f, out)) {
                ++done;
                CHECK(out == payload);
            }
        }
        CHECK(done == 1);
        CHECK(r.open_datagrams() == 0);
        CHECK(r.buffered_bytes() == 0);
    }
}

// Proves memory stays bounded: endless incomplete datagrams are evicted and counted, and stale
// ones expire by capture time.
TEST_CASE("reassembly memory is bounded and incomplete datagrams expire") {
    ReassemblyLimits lim;
    lim.max_datagrams = 8;
    lim.max_bytes = 64 * 1024;
    lim.timeout_ns = 1000;
    Ipv4Reassembler r(lim);
    std::vector<uint8_t> out;
    const auto chunk = pattern(1480, 1);
    for (int i = 0; i < 10000; ++i) {
        Ipv4Fragment f;
        f.id = uint16_t(i);
        f.protocol = 17;
        f.offset = 1480;  // first fragments never come
        f.size = 1480;
        f.more_fragments = true;
        f.data = chunk.data();
        f.time_ns = 0;
        CHECK_FALSE(r.add(f, out));
        REQUIRE(r.open_datagrams() <= 8);
        REQUIRE(r.buffered_bytes() <= lim.max_bytes);
    }
    CHECK(r.dropped() == 10000 - 8);
    Ipv4Fragment late;
    late.id = 60000;
    late.protocol = 17;
    late.size = 8;
    late.more_fragments = true;
    late.data = chunk.data();
    late.time_ns = 5000;  // later than every open datagram's timeout
    r.add(late, out);
    CHECK(r.open_datagrams() == 1);
    CHECK(r.dropped() == 10000);
    // Inconsistent fragments are counted, not trusted.
    Ipv4Fragment odd = late;
    odd.size = 7;  // a non-final fragment must carry whole 8-byte blocks
    CHECK_FALSE(r.add(odd, out));
    CHECK(r.malformed() == 1);
}

// Proves the link layers of common capture setups: Linux cooked (tcpdump -i any), raw IP,
// BSD loopback, and Ethernet with a VLAN tag.
TEST_CASE("Linux SLL, raw IP, loopback and VLAN captures are read") {
    const auto dir = pt_test::scratch_dir("pcap");
    const auto payload = pattern(100, 5);
    const auto ip = ipv4_udp(7502, payload);
    struct Case {
        const char* name;
        uint32_t linktype;
        std::vector<uint8_t> prefix;
    };
    std::vector<uint8_t> sll(16, 0);
    sll[14] = 0x08, sll[15] = 0x00;
    std::vector<uint8_t> vlan(18, 0);
    vlan[12] = 0x81, vlan[13] = 0x00, vlan[16] = 0x08, vlan[17] = 0x00;
    const std::vector<Case> cases = {
        {"sll", 113, sll}, {"raw", 101, {}}, {"loop", 0, {2, 0, 0, 0}}, {"vlan", 1, vlan}};
    for (const auto& c : cases) {
        INFO(c.name);
        std::vector<uint8_t> rec = c.prefix;
        rec.insert(rec.end(), ip.begin(), ip.end());
        const auto path = (dir / (std::string(c.name) + ".pcap")).string();
        write_bytes(path, pcap_file(c.linktype, {rec}));
        const auto got = read_all(path);
        REQUIRE(got.size() == 1);
        CHECK(got[0].payload == payload);
        CHECK(got[0].dst_port == 7502);
        CHECK(got[0].src_port == 7777);
    }
}

// Proves bad files fail with a one-line error naming the file, and damaged records are counted.
TEST_CASE("bad pcap files: missing, empty, wrong magic, truncated, damaged records") {
    const auto dir = pt_test::scratch_dir("pcap");
    const std::string missing = (dir / "nope.pcap").string();
    CHECK_THROWS_WITH(PcapReader(missing), missing + ": no such file");
    const std::string empty = (dir / "empty.pcap").string();
    write_bytes(empty, {});
    CHECK_THROWS_WITH(PcapReader(empty), empty + ": empty file (0 bytes), not a pcap capture");
    const std::string magic = (dir / "magic.pcap").string();
    auto bytes = pcap_file(1, {});
    bytes[0] = 0x42;
    write_bytes(magic, bytes);
    CHECK_THROWS_WITH(PcapReader(magic), Catch::Contains(magic + ": not a readable pcap file"));
    const std::string text = (dir / "text.pcap").string();
    write_bytes(text, std::vector<uint8_t>{'h', 'e', 'l', 'l', 'o', '\n'});
    CHECK_THROWS_AS(PcapReader(text), PcapError);

    // A capture cut in the middle of its third record: two datagrams, then a flagged stop.
    const auto path = (dir / "cut.pcap").string();
    {
        PcapWriter w(path);
        for (int i = 0; i < 3; ++i) {
            UdpDatagram d;
            d.dst_port = 7502;
            d.payload = pattern(1000, uint8_t(i));
            w.write(d);
        }
    }
    auto full = file_bytes(path);
    full.resize(full.size() - 500);
    write_bytes(path, full);
    PcapCounters c;
    CHECK(read_all(path, &c).size() == 2);
    CHECK(c.truncated_file);
    CHECK_FALSE(c.error.empty());

    // Damaged records: IPv4 total length past the frame, a UDP length past the datagram, a
    // non-UDP protocol, an ARP frame. All counted, none returned, no crash.
    auto good = ipv4_udp(7502, pattern(64, 1));
    auto too_long = good;
    too_long[2] = 0x40;  // total length 16 KB
    auto bad_udp = good;
    bad_udp[24] = 0x10;  // UDP length 4 KB
    auto tcp = good;
    tcp[9] = 6;
    std::vector<uint8_t> eth(14, 0);
    eth[12] = 0x08;
    auto frame = [&](const std::vector<uint8_t>& ip) {
        std::vector<uint8_t> f = eth;
        f.insert(f.end(), ip.begin(), ip.end());
        return f;
    };
    std::vector<uint8_t> arp(42, 0);
    arp[12] = 0x08, arp[13] = 0x06;
    const auto dmg = (dir / "damaged.pcap").string();
    write_bytes(dmg, pcap_file(1, {frame(too_long), frame(bad_udp), frame(tcp), arp, frame(good)}));
    const auto got = read_all(dmg, &c);
    REQUIRE(got.size() == 1);
    CHECK(got[0].payload == pattern(64, 1));
    CHECK(c.malformed == 2);
    CHECK(c.non_udp == 2);
}

// Proves random bytes after a valid pcap header never crash the reader.
TEST_CASE("random records never crash the pcap reader") {
    std::mt19937 rng(11);
    const auto dir = pt_test::scratch_dir("pcap");
    for (int trial = 0; trial < 200; ++trial) {
        std::vector<std::vector<uint8_t>> recs;
        for (int k = 0; k < 5; ++k) {
            std::vector<uint8_t> r(rng() % 200);
            for (auto& x : r) x = uint8_t(rng());
            if (r.size() > 14 && (rng() & 1)) r[12] = 0x08, r[13] = 0, r[14] = 0x45;
            recs.push_back(r);
        }
        auto bytes = pcap_file(trial % 2 ? 1 : 101, recs);
        if (trial % 3 == 0) bytes.resize(bytes.size() - rng() % 40);
        const auto path = (dir / "rand.pcap").string();
        write_bytes(path, bytes);
        try {
            PcapCounters c;
            read_all(path, &c);
            CHECK(c.frames <= 5);
        } catch (const PcapError&) {
        }
    }
}
