// Internal: the worker's line outputs other than TCP (UDP, file), rebuilt on reload when their
// settings change. Their readers never see a TCP greeting, so the VERSION line reaches them
// here: first in each file, and on UDP at start, every version_interval_s and when it changes.
#pragma once

#include <chrono>
#include <memory>
#include <string>

#include "persontrack/daemon/config.h"
#include "persontrack/output/file_sink.h"
#include "persontrack/output/udp_publisher.h"
#include "persontrack/perception/frame_result.h"

namespace persontrack::daemon {

class Sinks {
public:
    using Clock = std::chrono::steady_clock;

    // Throws std::runtime_error for a destination or file that cannot be used. A new UDP
    // publisher or file gets `version` first.
    void configure(const OutputConfig& o, const std::string& version);
    // A changed VERSION (sensor restart, new preset): sent and written now.
    void set_version(const std::string& version);
    // The periodic VERSION datagram, when due.
    void tick(Clock::time_point now);

    void line(const std::string& line);  // STATUS / ERROR to both
    void frame(const perception::FrameResult& result, const std::string& line, uint64_t time_ns,
               double latency_ms);  // TRACKS: split for UDP, whole to the file
    void flush();

private:
    void send_version(Clock::time_point now);

    std::unique_ptr<output::UdpPublisher> udp_;
    std::unique_ptr<output::FileSink> file_;
    UdpConfig udp_config_;
    FileConfig file_config_;
    std::string version_;
    Clock::time_point next_version_{};
};

}  // namespace persontrack::daemon
