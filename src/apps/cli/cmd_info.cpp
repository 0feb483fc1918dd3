// `persontrack info`: what a capture holds: streams, ports, packet sizes, fragments, frames.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>

#include "commands.h"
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

int run_info(const InfoOptions& o) {
    if (!std::filesystem::exists(o.pcap)) {
        std::cerr << "persontrack info: " << o.pcap << ": no such file\n";
        return kExitNoInput;
    }
    // Pass 1: every datagram, by destination port and size.
    std::map<int, std::map<size_t, ull>> ports;
    io::PcapCounters pc;
    std::string link;
    uint64_t first_ns = 0, last_ns = 0, datagrams = 0;
    try {
        io::PcapReader reader(o.pcap);
        link = reader.link_type();
        io::UdpDatagram d;
        while (reader.next(d)) {
            if (datagrams++ == 0) first_ns = d.timestamp_ns;
            last_ns = d.timestamp_ns;
            ++ports[d.dst_port][d.payload.size()];
        }
        pc = reader.counters();
    } catch (const io::PcapError& e) {
        std::cerr << "persontrack info: " << e.what() << "\n";
        return kExitDataErr;
    }
    std::printf("file: %s (%llu bytes), link type %s, %llu records, %.3f s\n", o.pcap.c_str(),
                ull(std::filesystem::file_size(o.pcap)), link.c_str(), ull(pc.frames),
                datagrams ? double(last_ns - first_ns) * 1e-9 : 0.0);
    std::printf(
        "udp: %llu datagrams; %llu IPv4 fragments, %llu datagrams reassembled, %llu "
        "dropped; %llu non-UDP records, %llu malformed\n",
        ull(datagrams), ull(pc.ipv4_fragments), ull(pc.reassembled), ull(pc.reassembly_dropped),
        ull(pc.non_udp), ull(pc.malformed));
    if (pc.truncated_file) std::printf("warning: the file is truncated (%s)\n", pc.error.c_str());

    const std::string meta = io::metadata_path_for(o.pcap, o.meta);
    std::optional<ouster::SensorInfo> info;
    if (!meta.empty()) {
        try {
            info = ouster::load_metadata(meta);
        } catch (const ouster::MetadataError& e) {
            std::cerr << "persontrack info: " << e.what() << "\n";
            return std::filesystem::exists(meta) ? kExitDataErr : kExitNoInput;
        }
    }
    const int lidar_port = o.lidar_port >= 0 ? o.lidar_port : info ? info->udp_port_lidar : -1;
    const int imu_port = o.imu_port >= 0 ? o.imu_port : info ? info->udp_port_imu : -1;
    for (const auto& [port, sizes] : ports) {
        ull n = 0;
        for (const auto& kv : sizes) n += kv.second;
        std::printf("port %d: %llu datagrams%s%s\n", port, n,
                    port == lidar_port ? " (metadata: lidar)" : "",
                    port == imu_port ? " (metadata: imu)" : "");
        for (const auto& [size, count] : sizes)
            std::printf("  %llu x %zu bytes: %s\n", count, size, guess_stream(size).c_str());
    }
    if (!info) {
        std::printf("metadata: none (give --meta M.json for frames and loss)\n");
        return kExitOk;
    }
    const ouster::PacketFormat pf = ouster::make_packet_format(*info);
    std::printf(
        "metadata: %s: %s %s, %s, %s, %d x %d, lidar port %d (%zu-byte packets), imu "
        "port %d\n",
        meta.c_str(), info->prod_line.c_str(), info->fw_rev.c_str(), info->lidar_mode.c_str(),
        ouster::to_string(info->udp_profile_lidar), info->pixels_per_column,
        info->columns_per_frame, lidar_port, pf.lidar_packet_size, imu_port);

    // Pass 2: batch the lidar stream into scans.
    int first = -1, last = -1;
    io::CaptureCallbacks cb;
    cb.on_scan = [&](const ouster::LidarScan& s) {
        if (first < 0) first = s.frame_id;
        last = s.frame_id;
        return true;
    };
    const io::CaptureStats st = io::decode_capture(o.pcap, *info, cb, lidar_port, imu_port);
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
    const std::string mismatch = ouster::size_mismatch_message(b, pf);
    if (!mismatch.empty()) std::printf("warning: %s\n", mismatch.c_str());
    return kExitOk;
}

}  // namespace

void add_info(CLI::App& app, int& exit_code) {
    auto o = std::make_shared<InfoOptions>();
    CLI::App* sub = app.add_subcommand(
        "info", "Show a capture's streams, ports, packet sizes, fragments and frames");
    sub->add_option("pcap", o->pcap, "Capture (.pcap)")->required();
    sub->add_option("--meta", o->meta, "Sensor metadata JSON (default: the .json beside the pcap)");
    sub->add_option("--lidar-port", o->lidar_port, "Lidar UDP port (default: from the metadata)");
    sub->add_option("--imu-port", o->imu_port, "IMU UDP port (default: from the metadata)");
    sub->callback([o, &exit_code] { exit_code = run_info(*o); });
}

}  // namespace persontrack::cli
