// `persontrack info`: what a capture holds: streams, ports, packet sizes, fragments, frames.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>

#include "capture_input.h"
#include "commands.h"
#include "input_error.h"
#include "persontrack/exit_codes.h"
#include "persontrack/io/pcap_scans.h"
#include "persontrack/ouster/metadata.h"
#include "persontrack/ouster/packet_format.h"

namespace persontrack::cli {
namespace {

struct InfoOptions {
    std::string pcap, meta;
    int lidar_port = -1, imu_port = -1;
};

using ull = unsigned long long;

// "fits RNG19_RFL8_SIG16_NIR16 with 128 channels" for a size any Ouster lidar packet can have.
std::string guess_stream(size_t size) {
    if (size == ouster::kImuPacketSize) return "IMU (LEGACY 48 bytes)";
    std::string out;
    for (int h : {16, 32, 64, 128}) {
        ouster::LidarProfile p{};
        if (ouster::profile_for_packet_size(size, h, 16, p)) {
            if (!out.empty()) out += " or ";
            out += std::string("lidar ") + ouster::to_string(p) + " " + std::to_string(h) + " ch";
        }
    }
    return out.empty() ? "not an Ouster packet size" : out;
}

// Pass 1: every datagram, by destination port and size.
struct Datagrams {
    std::map<int, std::map<size_t, ull>> ports;
    io::PcapCounters pcap;
    std::string link;
    uint64_t first_ns = 0, last_ns = 0, count = 0;
};

Datagrams read_datagrams(const std::string& pcap) {
    Datagrams out;
    io::PcapReader reader(pcap);
    out.link = reader.link_type();
    io::UdpDatagram d;
    while (reader.next(d)) {
        if (out.count++ == 0) out.first_ns = d.timestamp_ns;
        out.last_ns = d.timestamp_ns;
        ++out.ports[d.dst_port][d.payload.size()];
    }
    out.pcap = reader.counters();
    return out;
}

void print_datagrams(const std::string& pcap, const Datagrams& g, int lidar_port, int imu_port) {
    const io::PcapCounters& pc = g.pcap;
    std::printf("file: %s (%llu bytes), link type %s, %llu records, %.3f s\n", pcap.c_str(),
                ull(std::filesystem::file_size(pcap)), g.link.c_str(), ull(pc.frames),
                g.count ? double(g.last_ns - g.first_ns) * 1e-9 : 0.0);
    std::printf(
        "udp: %llu datagrams; %llu IPv4 fragments, %llu datagrams reassembled, %llu "
        "dropped; %llu non-UDP records, %llu malformed\n",
        ull(g.count), ull(pc.ipv4_fragments), ull(pc.reassembled), ull(pc.reassembly_dropped),
        ull(pc.non_udp), ull(pc.malformed));
    for (const auto& [port, sizes] : g.ports) {
        ull n = 0;
        for (const auto& kv : sizes) n += kv.second;
        std::printf("port %d: %llu datagrams%s%s\n", port, n,
                    port == lidar_port ? " (metadata: lidar)" : "",
                    port == imu_port ? " (metadata: imu)" : "");
        for (const auto& [size, count] : sizes)
            std::printf("  %llu x %zu bytes: %s\n", count, size, guess_stream(size).c_str());
    }
}

// Pass 2: the lidar stream batched into scans.
void print_scans(const CaptureInput& in, int imu_port) {
    const ouster::SensorInfo& info = in.info;
    const ouster::PacketFormat pf = ouster::make_packet_format(info);
    std::printf(
        "metadata: %s: %s %s, %s, %s, %d x %d, lidar port %d (%zu-byte packets), imu "
        "port %d\n",
        in.meta.c_str(), info.prod_line.c_str(), info.fw_rev.c_str(), info.lidar_mode.c_str(),
        ouster::to_string(info.udp_profile_lidar), info.pixels_per_column, info.columns_per_frame,
        in.lidar_port, pf.lidar_packet_size, imu_port);
    int first = -1, last = -1;
    io::CaptureCallbacks cb;
    cb.on_scan = [&](const ouster::LidarScan& s) {
        if (first < 0) first = s.frame_id;
        last = s.frame_id;
        return true;
    };
    const io::CaptureStats st = io::decode_capture(in.pcap, info, cb, in.lidar_port, imu_port);
    const ouster::BatcherCounters& b = st.batcher;
    std::printf(
        "lidar: %llu packets accepted; dropped: %llu wrong size, %llu bad CRC, %llu late; "
        "%llu CRC-verified\n",
        ull(b.packets), ull(b.wrong_size), ull(b.bad_crc), ull(b.late_packets), ull(b.crc_ok));
    std::printf("frames: %llu scans (%llu complete, %llu incomplete)", ull(st.scans),
                ull(b.complete_scans), ull(b.incomplete_scans));
    if (first >= 0) std::printf(", frame_id %d..%d", first, last);
    std::printf(
        "; %llu lost columns, %llu invalid columns, %llu bad measurement ids, %llu sensor "
        "restarts, %llu unfinished at the end\n",
        ull(b.lost_columns), ull(b.invalid_columns), ull(b.bad_measurement_id),
        ull(b.init_id_changes), ull(b.unfinished_at_end));
    std::printf("imu: %llu packets\n", ull(st.imu_datagrams));
    std::fflush(stdout);
    judge_decoding("info", in, st);
}

int run_info(const InfoOptions& o) {
    try {
        const CaptureInput in = open_capture_optional_meta(o.pcap, o.meta, o.lidar_port);
        const Datagrams g = read_datagrams(o.pcap);
        const bool meta = !in.meta.empty();
        const int imu_port = o.imu_port >= 0 ? o.imu_port : meta ? in.info.udp_port_imu : -1;
        print_datagrams(o.pcap, g, in.lidar_port, imu_port);
        if (!meta) {
            const std::string cut = truncation_warning(o.pcap, g.pcap, 0);
            if (!cut.empty()) warn("info", cut);
            std::printf("metadata: none (give --meta M.json for frames and loss)\n");
            return kExitOk;
        }
        print_scans(in, imu_port);
        return kExitOk;
    } catch (const std::exception&) {
        return report_current("info", std::current_exception(), o.pcap);
    }
}

}  // namespace

void add_info(CLI::App& app, int& exit_code) {
    auto o = std::make_shared<InfoOptions>();
    CLI::App* sub = app.add_subcommand(
        "info", "Show a capture's streams, ports, packet sizes, fragments and frames");
    sub->add_option("pcap", o->pcap, "Capture (.pcap)")->required();
    sub->add_option("--meta", o->meta, "Sensor metadata JSON (default: the .json beside the pcap)");
    sub->add_option("--lidar-port", o->lidar_port, "Lidar UDP port (default: from the metadata)")
        ->check(CLI::Range(1, 65535));
    sub->add_option("--imu-port", o->imu_port, "IMU UDP port (default: from the metadata)")
        ->check(CLI::Range(1, 65535));
    sub->callback([o, &exit_code] { exit_code = run_info(*o); });
}

}  // namespace persontrack::cli
