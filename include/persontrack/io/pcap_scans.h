// A capture's lidar packets decoded into scans: pcap reading, port demux and batching in one call,
// shared by the CLI commands, the tests and the benchmarks.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "persontrack/io/pcap_reader.h"
#include "persontrack/ouster/imu_packet.h"
#include "persontrack/ouster/lidar_scan.h"
#include "persontrack/ouster/scan_batcher.h"
#include "persontrack/ouster/sensor_info.h"

namespace persontrack::io {

struct CaptureStats {
    PcapCounters pcap;
    ouster::BatcherCounters batcher;
    uint64_t lidar_datagrams = 0;  // to the lidar port
    uint64_t imu_datagrams = 0;    // to the IMU port (or 48 bytes when both ports are the same)
    uint64_t other_datagrams = 0;  // any other port
    uint64_t scans = 0;            // scans handed to on_scan
    // The daemon's lidar-mode check (ouster/mode_check.h): set when the packets fit the metadata's
    // size but belong to another width; reading stops there and that scan is not handed on.
    std::string mode_mismatch;
};

struct CaptureCallbacks {
    // Each lidar payload in capture order, before batching (e.g. for the digest).
    std::function<void(const UdpDatagram&)> on_lidar_packet;
    std::function<void(const UdpDatagram&, const ouster::ImuSample&)> on_imu;
    // Each finished scan; return false to stop reading.
    std::function<bool(const ouster::LidarScan&)> on_scan;
};

// The metadata for a capture: meta when given, else X.json beside X.pcap; "" when neither exists.
std::string metadata_path_for(const std::string& pcap_path, const std::string& meta);

// Ports < 0 take the metadata's. Throws PcapError for an unreadable file.
CaptureStats decode_capture(const std::string& pcap_path, const ouster::SensorInfo& info,
                            const CaptureCallbacks& callbacks, int lidar_port = -1,
                            int imu_port = -1);

// The mode check over the capture's first scans only (a few ms), for tools that stop at the
// first scan: the mismatch message, or "" when the stream fits (or is too short to tell).
std::string capture_mode_mismatch(const std::string& pcap_path, const ouster::SensorInfo& info,
                                  int lidar_port = -1, int imu_port = -1);

}  // namespace persontrack::io
