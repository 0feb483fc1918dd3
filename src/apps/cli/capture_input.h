// The steps every capture-reading tool shares, so each says the same for the same bad input:
// find and load the metadata, check the stream fits it, and judge what the decoding saw.
#pragma once

#include <string>

#include "persontrack/io/pcap_scans.h"
#include "persontrack/ouster/sensor_info.h"

namespace persontrack::cli {

struct CaptureInput {
    std::string pcap;
    std::string meta;  // the metadata file used ("" when none was needed and none was found)
    ouster::SensorInfo info;
    int lidar_port = -1;  // the port the lidar stream is read from
};

// Checks the capture is there, finds its metadata (meta, else X.json beside X.pcap), loads it and
// runs the lidar-mode check on the first scans. Throws CliError (and the layers' own errors).
CaptureInput open_capture(const std::string& pcap, const std::string& meta, int lidar_port = -1);
// The same when metadata is optional (`info`): info stays default and meta "" without one.
CaptureInput open_capture_optional_meta(const std::string& pcap, const std::string& meta,
                                        int lidar_port = -1);

// After decoding: throws CliError when the stream did not fit (mode, profile, port, no scan);
// warns once about a truncated capture or packets of another size next to good ones.
void judge_decoding(const char* tool, const CaptureInput& in, const io::CaptureStats& st);

// The warning for a truncated capture (pcap counters say where), "" when it is whole.
std::string truncation_warning(const std::string& pcap, const io::PcapCounters& c, uint64_t scans);

}  // namespace persontrack::cli
