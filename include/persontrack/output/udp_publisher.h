// The track stream over UDP: each line is one datagram (newline-terminated) to every
// destination; a TRACKS line too long for one datagram is split into parts.
#pragma once

#include <boost/asio/io_context.hpp>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "persontrack/perception/frame_result.h"

namespace persontrack::output {

struct UdpPublisherOptions {
    std::vector<std::string> destinations;  // "HOST:PORT" literal IPv4/IPv6, unicast or multicast
    size_t max_datagram_bytes = 1472;
    int multicast_ttl = 1;
};

struct UdpPublisherCounters {
    uint64_t datagrams = 0;
    uint64_t split_frames = 0;  // frames sent as more than one datagram
    uint64_t send_errors = 0;   // would-block or unreachable; the datagram is dropped
    uint64_t oversize = 0;      // a line that cannot fit even alone (dropped)
};

// TRACKS lines of one frame, each within max_bytes including the newline. One line when it
// fits; else the tracks are shared out over lines carrying "part" (1-based) and "parts".
std::vector<std::string> split_tracks_lines(const perception::FrameResult& result,
                                            uint64_t host_time_ns, double latency_ms,
                                            size_t max_bytes);

class UdpPublisher {
public:
    // Throws std::runtime_error "udp destination X: reason" for a bad destination.
    explicit UdpPublisher(const UdpPublisherOptions& options);
    ~UdpPublisher();
    UdpPublisher(const UdpPublisher&) = delete;
    UdpPublisher& operator=(const UdpPublisher&) = delete;

    // Never blocks: a datagram the kernel will not take now is counted and dropped.
    void send_frame(const perception::FrameResult& result, uint64_t host_time_ns,
                    double latency_ms);
    void send_line(const std::string& line);  // STATUS / ERROR; dropped if over the limit
    const UdpPublisherCounters& counters() const { return counters_; }
    bool empty() const;

private:
    void send_datagram(const std::string& text);
    struct Sockets;
    std::unique_ptr<Sockets> sockets_;
    UdpPublisherOptions options_;
    UdpPublisherCounters counters_;
};

}  // namespace persontrack::output
