// `persontrack digest`: the Ouster SDK's decode digest of a capture, for a diff against the SDK.
#include <iostream>

#include "capture_input.h"
#include "commands.h"
#include "input_error.h"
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
    try {
        const CaptureInput in = open_capture(o.pcap, o.meta, o.lidar_port);
        const ouster::PacketFormat pf = ouster::make_packet_format(in.info);
        ouster::DigestBuilder digest(pf);
        io::CaptureCallbacks cb;
        cb.on_lidar_packet = [&](const io::UdpDatagram& d) {
            if (d.payload.size() == pf.lidar_packet_size) digest.add_packet(d.payload.data());
        };
        cb.on_scan = [&](const ouster::LidarScan& s) {
            digest.add_scan(s);
            return true;
        };
        const io::CaptureStats st = io::decode_capture(in.pcap, in.info, cb, in.lidar_port);
        judge_decoding("digest", in, st);
        std::cout << digest.json().dump(4) << "\n";
        return kExitOk;
    } catch (const std::exception&) {
        return report_current("digest", std::current_exception(), o.pcap);
    }
}

}  // namespace

void add_digest(CLI::App& app, int& exit_code) {
    auto o = std::make_shared<DigestOptions>();
    CLI::App* sub = app.add_subcommand(
        "digest", "Print the decode digest of a capture in the Ouster SDK's *_digest.json format");
    sub->add_option("pcap", o->pcap, "Capture (.pcap)")->required();
    sub->add_option("--meta", o->meta, "Sensor metadata JSON (default: the .json beside the pcap)");
    sub->add_option("--lidar-port", o->lidar_port, "Lidar UDP port (default: from the metadata)")
        ->check(CLI::Range(1, 65535));
    sub->callback([o, &exit_code] { exit_code = run_digest(*o); });
}

}  // namespace persontrack::cli
