// The offline runner shared by `persontrack replay`, bench and tests: a capture through the
// decoder and the pipeline into TRACKS lines, optionally paced like the live sensor.
#pragma once

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

#include "persontrack/io/pcap_reader.h"
#include "persontrack/ouster/scan_batcher.h"
#include "persontrack/perception/frame_result.h"
#include "persontrack/perception/params.h"

namespace persontrack::daemon {

// what() is one line naming the file; exit_code is one of persontrack/exit_codes.h.
struct ReplayError : std::runtime_error {
    ReplayError(const std::string& what, int code) : std::runtime_error(what), exit_code(code) {}
    int exit_code;
};

struct ReplayOptions {
    std::string pcap_path;
    std::string meta_path;  // "" = the capture's JSON beside it (X.pcap -> X.json)
    // 0: every frame, as fast as possible. R > 0: scans arrive at R times capture speed and a
    // single pipeline worker takes the newest waiting scan (the daemon's rule), so frames it
    // could not finish in time are skipped: processed/total is the thesis's Frequency.
    double rate = 0;
    // With rate > 0: keep time on a virtual clock advanced by the measured processing time
    // instead of sleeping. Same skips as real time, without the wait (for the suite and tests).
    bool virtual_clock = false;
    bool zero_latency = false;  // write latency_ms 0, so two runs give byte-identical files
    int lidar_port = 0;         // 0: the metadata's udp_port_lidar, else any lidar-sized packet
    int64_t max_frames = -1;    // stop after this many scans (-1: all)
    perception::PipelineParams params = perception::preset_params("default");
    bool frame_period_from_sensor = true;  // params.frame_period_s from the lidar mode
};

struct ReplayStats {
    uint64_t datagrams = 0;
    uint64_t lidar_packets = 0;  // handed to the batcher
    uint64_t other_packets = 0;  // IMU and anything else
    uint64_t scans = 0;          // scans assembled (complete or not)
    uint64_t processed = 0;      // frames through the pipeline = TRACKS lines
    uint64_t skipped = 0;        // paced: scans replaced by a newer one while the worker was busy
    double processing_ms_median = 0, processing_ms_max = 0, processing_ms_total = 0;
    double capture_s = 0;  // capture time spanned by the scans so far
    double wall_s = 0;
    io::PcapCounters pcap;
    ouster::BatcherCounters batcher;
};

// Called once per processed frame with the pipeline's result and its TRACKS line (no newline).
using ReplaySink = std::function<void(const perception::FrameResult&, const std::string& line)>;
// Called after each processed frame with the running counts (throttle in the caller).
using ReplayProgress = std::function<void(const ReplayStats&)>;

// Deterministic for a given capture, metadata and params when rate is 0 (every field but
// latency_ms, which zero_latency fixes too). The TRACKS "time" is the frame's capture time.
// Throws ReplayError for a missing/malformed capture or metadata.
ReplayStats run_offline_replay(const ReplayOptions& options, const ReplaySink& sink,
                               const ReplayProgress& progress = {});

// X.pcap -> X.json (the convention of the Ouster samples and `persontrack sim --meta-out`).
std::string metadata_beside(const std::string& pcap_path);

}  // namespace persontrack::daemon
