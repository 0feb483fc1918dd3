// open_capture and judge_decoding: the shared checks of the capture-reading tools.
#include "capture_input.h"

#include <filesystem>

#include "input_error.h"
#include "persontrack/ouster/metadata.h"
#include "persontrack/ouster/packet_format.h"

namespace persontrack::cli {
namespace {

void need_file(const std::string& path, Problem missing) {
    try {
        require_file(path);
    } catch (const CliError& e) {
        throw CliError(missing, "", e.what());
    }
}

CaptureInput load(const std::string& pcap, const std::string& meta_path, int lidar_port) {
    need_file(meta_path, Problem::MissingMetadata);
    CaptureInput in;
    in.pcap = pcap;
    in.meta = meta_path;
    in.info = ouster::load_metadata(meta_path);
    if (in.info.columns_per_frame <= 0 || in.info.pixels_per_column <= 0)
        throw CliError(Problem::BadMetadata, meta_path, "no usable lidar_mode / pixels_per_column");
    in.lidar_port = lidar_port >= 0 ? lidar_port : in.info.udp_port_lidar;
    const std::string mode = io::capture_mode_mismatch(pcap, in.info, in.lidar_port);
    if (!mode.empty()) throw CliError(Problem::ModeMismatch, pcap, mode);
    return in;
}

}  // namespace

CaptureInput open_capture(const std::string& pcap, const std::string& meta, int lidar_port) {
    need_file(pcap, Problem::MissingInput);
    const std::string found = io::metadata_path_for(pcap, meta);
    if (found.empty()) throw CliError(Problem::MissingMetadata, pcap);
    return load(pcap, found, lidar_port);
}

CaptureInput open_capture_optional_meta(const std::string& pcap, const std::string& meta,
                                        int lidar_port) {
    need_file(pcap, Problem::MissingInput);
    const std::string found = io::metadata_path_for(pcap, meta);
    if (found.empty()) {
        CaptureInput in;
        in.pcap = pcap;
        in.lidar_port = lidar_port;
        return in;
    }
    return load(pcap, found, lidar_port);
}

std::string truncation_warning(const std::string& pcap, const io::PcapCounters& c, uint64_t scans) {
    if (!c.truncated_file) return {};
    std::string at = c.whole_bytes ? " at byte " + std::to_string(c.whole_bytes) : "";
    return pcap + ": truncated" + at + " after " + std::to_string(c.frames) + " whole records (" +
           c.error + "); " + std::to_string(scans) + " scans came out before the cut";
}

void judge_decoding(const char* tool, const CaptureInput& in, const io::CaptureStats& st) {
    if (!st.mode_mismatch.empty()) throw CliError(Problem::ModeMismatch, in.pcap, st.mode_mismatch);
    const ouster::PacketFormat pf = ouster::make_packet_format(in.info);
    const std::string sizes = ouster::size_mismatch_message(st.batcher, pf);
    if (!sizes.empty() && st.batcher.packets == 0)
        throw CliError(Problem::WrongProfile, in.pcap, sizes);
    if (st.lidar_datagrams == 0)
        throw CliError(Problem::NoLidarPackets, in.pcap,
                       "no packets to lidar port " + std::to_string(in.lidar_port) +
                           " (see `persontrack info` for the capture's ports; --lidar-port P)");
    if (!sizes.empty()) warn(tool, in.pcap + ": " + sizes);
    const std::string cut = truncation_warning(in.pcap, st.pcap, st.scans);
    if (!cut.empty()) warn(tool, cut);
    if (st.scans == 0) throw CliError(Problem::NoScan, in.pcap);
}

}  // namespace persontrack::cli
