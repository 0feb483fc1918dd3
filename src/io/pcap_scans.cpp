// decode_capture: PcapReader -> port demux -> ScanBatcher -> callbacks.
#include "persontrack/io/pcap_scans.h"

#include <filesystem>

#include "persontrack/ouster/mode_check.h"

namespace persontrack::io {

std::string metadata_path_for(const std::string& pcap, const std::string& meta) {
    if (!meta.empty()) return meta;
    std::filesystem::path p(pcap);
    p.replace_extension(".json");
    std::error_code ec;
    return std::filesystem::exists(p, ec) ? p.string() : std::string();
}

CaptureStats decode_capture(const std::string& path, const ouster::SensorInfo& info,
                            const CaptureCallbacks& cb, int lidar_port, int imu_port) {
    if (lidar_port < 0) lidar_port = info.udp_port_lidar;
    if (imu_port < 0) imu_port = info.udp_port_imu;
    PcapReader reader(path);
    ouster::ScanBatcher batcher(info);
    CaptureStats st;
    UdpDatagram d;
    ouster::LidarScan scan;
    ouster::ModeCheck mode;
    const ouster::ImuFormat imu_format = ouster::make_imu_format(info);
    std::vector<ouster::ImuSample> imu;
    bool go = true;
    auto deliver = [&](const ouster::LidarScan& s) {
        const ouster::ModeVerdict v = ouster::check_mode(mode, s, batcher.counters(), info);
        if (v.drop) {
            st.mode_mismatch = v.reason;
            go = false;
            return;
        }
        ++st.scans;
        if (cb.on_scan && !cb.on_scan(s)) go = false;
    };
    while (go && reader.next(d)) {
        const bool to_lidar = d.dst_port == lidar_port;
        const bool to_imu = d.dst_port == imu_port;
        // One port for both streams (a supported sensor setting): IMU packets are those of the
        // IMU profile's size.
        const bool is_imu = to_imu && (!to_lidar || d.payload.size() == imu_format.packet_size);
        if (is_imu) {
            ++st.imu_datagrams;
            if (cb.on_imu &&
                ouster::parse_imu_samples(imu_format, d.payload.data(), d.payload.size(), imu))
                for (const ouster::ImuSample& s : imu) cb.on_imu(d, s);
            continue;
        }
        if (!to_lidar) {
            ++st.other_datagrams;
            continue;
        }
        ++st.lidar_datagrams;
        if (cb.on_lidar_packet) cb.on_lidar_packet(d);
        if (batcher.add(d.payload.data(), d.payload.size(), scan)) deliver(scan);
    }
    while (go && batcher.flush(scan)) deliver(scan);
    st.pcap = reader.counters();
    st.batcher = batcher.counters();
    return st;
}

std::string capture_mode_mismatch(const std::string& path, const ouster::SensorInfo& info,
                                  int lidar_port, int imu_port) {
    int scans = 0;
    CaptureCallbacks cb;
    cb.on_scan = [&](const ouster::LidarScan&) { return ++scans < ouster::kNarrowScans; };
    return decode_capture(path, info, cb, lidar_port, imu_port).mode_mismatch;
}

}  // namespace persontrack::io
