// Internal: the worker's line outputs other than TCP (UDP, file); rebuilt on reload when their
// settings change.
#pragma once

#include <memory>

#include "persontrack/daemon/config.h"
#include "persontrack/output/file_sink.h"
#include "persontrack/output/udp_publisher.h"

namespace persontrack::daemon {

struct Sinks {
    std::unique_ptr<output::UdpPublisher> udp;
    std::unique_ptr<output::FileSink> file;
    UdpConfig udp_config;
    FileConfig file_config;

    // Throws std::runtime_error for a destination or file that cannot be used.
    void configure(const OutputConfig& o);
};

}  // namespace persontrack::daemon
