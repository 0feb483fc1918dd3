// `persontrack digest`: the Ouster SDK's decode digest of a capture, for a diff against the SDK.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "persontrack/exit_codes.h"
#include "persontrack/io/pcap_scans.h"
#include "persontrack/ouster/digest.h"
#include "persontrack/ouster/metadata.h"

namespace persontrack::cli {
namespace {

struct DigestOptions {
    std::string pcap, meta;
    int lidar_port = -1;
};

int run_digest(const DigestOptions& o) {
    const std::string meta = io::metadata_path_for(o.pcap, o.meta);
    if (meta.empty()) {
        std::cerr << "persontrack digest: " << o.pcap
                  << ": no --meta given and no .json beside it\n";
        return kExitUsage;
    }
    if (!std::filesystem::exists(o.pcap)) {
        std::cerr << "persontrack digest: " << o.pcap << ": no such file\n";
        return kExitNoInput;
    }
    ouster::SensorInfo info;
    try {
        info = ouster::load_metadata(meta);
    } catch (const ouster::MetadataError& e) {
        std::cerr << "persontrack digest: " << e.what() << "\n";
        return std::filesystem::exists(meta) ? kExitDataErr : kExitNoInput;
    }
    const ouster::PacketFormat pf = ouster::make_packet_format(info);
    ouster::DigestBuilder digest(pf);
    io::CaptureCallbacks cb;
    cb.on_lidar_packet = [&](const io::UdpDatagram& d) {
        if (d.payload.size() == pf.lidar_packet_size) digest.add_packet(d.payload.data());
    };
    cb.on_scan = [&](const ouster::LidarScan& s) {
        digest.add_scan(s);
        return true;
    };
    io::CaptureStats st;
    try {
        st = io::decode_capture(o.pcap, info, cb, o.lidar_port);
    } catch (const io::PcapError& e) {
        std::cerr << "persontrack digest: " << e.what() << "\n";
        return kExitDataErr;
    }
    std::cout << digest.json().dump(4) << "\n";
    const std::string mismatch = ouster::size_mismatch_message(st.batcher, pf);
    if (!mismatch.empty())
        std::cerr << "persontrack digest: " << o.pcap << ": " << mismatch << "\n";
    if (st.pcap.truncated_file) {
        std::cerr << "persontrack digest: " << o.pcap << ": truncated after " << st.pcap.frames
                  << " records (" << st.pcap.error << ")\n";
        return kExitDataErr;
    }
    if (st.lidar_datagrams > 0 && st.batcher.packets == 0) return kExitDataErr;  // said above
    if (st.lidar_datagrams == 0) {
        std::cerr << "persontrack digest: " << o.pcap << ": no packets to lidar port "
                  << (o.lidar_port >= 0 ? o.lidar_port : info.udp_port_lidar) << "\n";
        return kExitDataErr;
    }
    return kExitOk;
}

}  // namespace

void add_digest(CLI::App& app, int& exit_code) {
    auto o = std::make_shared<DigestOptions>();
    CLI::App* sub = app.add_subcommand(
        "digest", "Print the decode digest of a capture in the Ouster SDK's *_digest.json format");
    sub->add_option("pcap", o->pcap, "Capture (.pcap)")->required();
    sub->add_option("--meta", o->meta, "Sensor metadata JSON (default: the .json beside the pcap)");
    sub->add_option("--lidar-port", o->lidar_port, "Lidar UDP port (default: from the metadata)");
    sub->callback([o, &exit_code] { exit_code = run_digest(*o); });
}

}  // namespace persontrack::cli
