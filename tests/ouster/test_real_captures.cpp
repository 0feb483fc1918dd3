// Decoder vs the Ouster SDK on the real captures in ../shared/ouster-samples (README.txt there).
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "persontrack/io/pcap_scans.h"
#include "persontrack/ouster/destagger.h"
#include "persontrack/ouster/digest.h"
#include "persontrack/ouster/metadata.h"
#include "persontrack/ouster/xyz_lut.h"
#include "support/paths.h"

using namespace persontrack;
using namespace persontrack::ouster;

namespace {

std::string sample(const std::string& name) { return (pt_test::samples_dir() / name).string(); }

template <typename T>
std::vector<T> read_array(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    REQUIRE(in);
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::vector<T> out(bytes.size() / sizeof(T));
    std::memcpy(out.data(), bytes.data(), out.size() * sizeof(T));
    return out;
}

// All scans of a capture, with the capture's counters.
std::vector<LidarScan> scans_of(const std::string& pcap, const SensorInfo& info,
                                io::CaptureStats* stats = nullptr) {
    std::vector<LidarScan> scans;
    io::CaptureCallbacks cb;
    cb.on_scan = [&](const LidarScan& s) {
        scans.push_back(s);
        return true;
    };
    const io::CaptureStats st = io::decode_capture(pcap, info, cb);
    if (stats) *stats = st;
    return scans;
}

nlohmann::ordered_json digest_of(const std::string& pcap, const SensorInfo& info) {
    DigestBuilder digest(make_packet_format(info));
    const size_t size = make_packet_format(info).lidar_packet_size;
    io::CaptureCallbacks cb;
    cb.on_lidar_packet = [&](const io::UdpDatagram& d) {
        if (d.payload.size() == size) digest.add_packet(d.payload.data());
    };
    cb.on_scan = [&](const LidarScan& s) {
        digest.add_scan(s);
        return true;
    };
    io::decode_capture(pcap, info, cb);
    return digest.json();
}

const char* kDigestCaptures[] = {"OS-1-32-G_v2.1.1_1024x10", "OS-2-32-U0_v2.0.0_1024x10",
                                 "OS-0-32-U1_v2.2.0_1024x10", "OS-2-128-U1_v2.3.0_1024x10",
                                 "OS-0-128-U1_v2.3.0_1024x10"};
const char* kReferenceCaptures[] = {"OS-1-32-G_v2.1.1_1024x10", "OS-2-32-U0_v2.0.0_1024x10",
                                    "OS-0-32-U1_v2.2.0_1024x10"};

}  // namespace

// Proves packet parsing (every field of every profile) and scan batching equal the SDK's: the
// md5 of each field over all packets, and of each field of the first scan, match its digest
// (every key, ENCODER_COUNT included, although the SDK's own check skips that one).
TEST_CASE("digest equals the SDK digest for all five captures") {
    PT_REQUIRE_SAMPLES();
    for (const char* base : kDigestCaptures) {
        SECTION(base) {
            const SensorInfo info = load_metadata(sample(std::string(base) + ".json"));
            const auto ours = digest_of(sample(std::string(base) + ".pcap"), info);
            std::ifstream in(sample(std::string(base) + "_digest.json"));
            const auto sdk = nlohmann::json::parse(in);
            for (const auto& [key, value] : sdk["packet_hash"].items()) {
                INFO(base << " packet_hash." << key);
                REQUIRE(ours["packet_hash"].contains(key));
                CHECK(ours["packet_hash"][key].get<std::string>() == value.get<std::string>());
            }
            CHECK(ours["packet_hash"].size() == sdk["packet_hash"].size());
            REQUIRE(ours["scans"].size() >= 1);
            for (const auto& [key, value] : sdk["scans"][0].items()) {
                INFO(base << " scans[0]." << key);
                REQUIRE(ours["scans"][0].contains(key));
                CHECK(ours["scans"][0][key].get<std::string>() == value.get<std::string>());
            }
        }
    }
}

// Proves the XYZ lookup table uses the SDK's formula (beam offsets, encoder angle, transforms)
// and destagger matches: every pixel within 1 mm of the SDK 0.13.1 outputs, ranges exact.
TEST_CASE("xyz and destaggered range equal the SDK reference outputs") {
    PT_REQUIRE_SAMPLES();
    for (const char* base : kReferenceCaptures) {
        SECTION(base) {
            const SensorInfo info = load_metadata(sample(std::string(base) + ".json"));
            const auto scans = scans_of(sample(std::string(base) + ".pcap"), info);
            REQUIRE(scans.size() >= 1);
            const LidarScan& s = scans[0];
            const std::string ref = "sdk0.13.1_reference_outputs/" + std::string(base);
            CHECK(s.range == read_array<uint32_t>(sample(ref + ".range_staggered.u32")));
            CHECK(destaggered(s.range, s.h, s.w, info.pixel_shift_by_row) ==
                  read_array<uint32_t>(sample(ref + ".range_destaggered.u32")));

            const auto want = read_array<double>(sample(ref + ".xyz_m.f64"));
            std::vector<double> xyz;
            cartesian(s, make_xyz_lut(info), xyz);
            REQUIRE(xyz.size() == want.size());
            double worst = 0;
            for (size_t i = 0; i < xyz.size(); ++i)
                worst = std::max(worst, std::abs(xyz[i] - want[i]));
            INFO("largest difference " << worst << " m");
            CHECK(worst < 0.001);
            std::vector<float> xyzf;
            cartesian(s, make_xyz_lut(info), xyzf);
            double worstf = 0;
            for (size_t i = 0; i < xyzf.size(); ++i)
                worstf = std::max(worstf, std::abs(double(xyzf[i]) - want[i]));
            CHECK(worstf < 0.001);
        }
    }
}

// Proves loss handling on a real lossy capture: IP-fragmented FW 1.14 packets reassemble, the
// missing packet's 16 columns are zero-filled and counted, the scan is reported incomplete.
TEST_CASE("fw1.14 lossy capture: first frame, 16 lost columns, one incomplete scan") {
    PT_REQUIRE_SAMPLES();
    const std::string base = "fw1.14_lossy/OS-1-32-U0_v1.14_512x10_lossy";
    const SensorInfo info = load_metadata(sample(base + ".json"));
    io::CaptureStats st;
    const auto scans = scans_of(sample(base + ".pcap"), info, &st);
    REQUIRE(scans.size() == 1);
    CHECK(scans[0].frame_id == 34266);
    CHECK(scans[0].range == read_array<uint32_t>(sample(base + ".range_staggered.u32")));
    for (int c = 48; c < 64; ++c) {
        CHECK(scans[0].status[c] == 0);
        for (int r = 0; r < scans[0].h; ++r) CHECK(scans[0].range[r * scans[0].w + c] == 0);
    }
    CHECK(scans[0].valid_columns == 512 - 16);
    CHECK(st.pcap.reassembled == 32);
    CHECK(st.batcher.packets == 32);
    CHECK(st.batcher.lost_columns == 16);
    CHECK(st.batcher.incomplete_scans == 1);
    CHECK(st.batcher.complete_scans == 0);
    CHECK(st.batcher.unfinished_at_end == 1);  // the last packet starts the next frame
}

// Proves reassembly of two sensors' fragmented packets on one port, and the size demux.
TEST_CASE("same_ports_legacy reassembles both sensors' packets") {
    PT_REQUIRE_SAMPLES();
    io::PcapReader reader(sample("same_ports_legacy.pcap"));
    io::UdpDatagram d;
    std::vector<size_t> sizes;
    while (reader.next(d)) sizes.push_back(d.payload.size());
    CHECK(std::count(sizes.begin(), sizes.end(), 24896) == 1);
    CHECK(std::count(sizes.begin(), sizes.end(), 12608) == 1);
    CHECK(reader.counters().reassembled >= 2);
    CHECK(reader.counters().reassembly_dropped == 0);
    CHECK(reader.counters().malformed == 0);
    for (const char* meta : {"same_ports_legacy.1.json", "same_ports_legacy.2.json"}) {
        const SensorInfo info = load_metadata(sample(meta));
        io::CaptureStats st;
        scans_of(sample("same_ports_legacy.pcap"), info, &st);
        INFO(meta);
        CHECK(st.batcher.packets == 1);     // its own sensor's packet is accepted
        CHECK(st.batcher.wrong_size == 1);  // the other sensor's is a counted drop
    }
}

// Proves the CRC64 check on a FW 3.x capture: all 34 packets verify, none is dropped.
TEST_CASE("crc_test.pcap: 34 packets with a valid CRC64") {
    PT_REQUIRE_SAMPLES();
    const SensorInfo info = load_metadata(sample("crc_test.json"));
    io::CaptureStats st;
    scans_of(sample("crc_test.pcap"), info, &st);
    CHECK(st.batcher.crc_ok == 34);
    CHECK(st.batcher.bad_crc == 0);
    CHECK(st.batcher.packets == 34);
}

// Proves the FW 3.x alert fields are read: the capture was taken with both states IMMINENT (1).
TEST_CASE("shot_limiting_test.pcap reports thermal and shot-limiting state") {
    PT_REQUIRE_SAMPLES();
    const SensorInfo info = load_metadata(sample("shot_limiting_test.json"));
    const PacketFormat pf = make_packet_format(info);
    io::PcapReader reader(sample("shot_limiting_test.pcap"));
    io::UdpDatagram d;
    int lidar = 0;
    while (reader.next(d)) {
        if (d.payload.size() != pf.lidar_packet_size) continue;
        ++lidar;
        CHECK(packet_crc_ok(pf, d.payload.data(), d.payload.size()));
        const LidarPacketHeader h = read_packet_header(pf, d.payload.data());
        CHECK(h.thermal_shutdown == 1);
        CHECK(h.shot_limiting == 1);
        CHECK(h.countdown_thermal_shutdown == 5);
        CHECK(h.countdown_shot_limiting == 0);
        CHECK(h.init_id == info.init_id);
        CHECK(std::to_string(h.prod_sn) == info.prod_sn);
    }
    CHECK(lidar == 1);
    io::CaptureStats st;
    // One packet of a 64-packet frame: accepted, CRC-checked, and (the capture's only scan) given
    // as one partial scan, as the SDK's frame source does with its one-packet captures.
    const auto scans = scans_of(sample("shot_limiting_test.pcap"), info, &st);
    REQUIRE(scans.size() == 1);
    CHECK(scans[0].valid_columns == 16);
    CHECK(st.batcher.packets == 1);
    CHECK(st.batcher.crc_ok == 1);
    CHECK(st.batcher.unfinished_at_end == 0);
}
