// A UDP socket receiving sensor packets on an Asio io_context: IPv4/IPv6, optional multicast
// group and source filter, SO_RCVBUF asked for and read back. The handler runs on the io thread.
#pragma once

#include <boost/asio/io_context.hpp>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

namespace persontrack::io {

struct UdpReceiverOptions {
    std::string bind = "0.0.0.0";  // "::" receives IPv6 and IPv4 (dual stack)
    int port = 7502;               // 0 picks a free port
    std::string multicast_group;   // joined when set
    std::string source_filter;     // only datagrams from this address are handed on
    int receive_buffer_bytes = 8388608;
    // SO_REUSEADDR: other sockets may bind the same port (multicast listeners side by side).
    // Off, a port another socket holds is an error instead of two readers sharing the packets.
    bool reuse_port = false;
};

// The port is held by another socket (and one of the two does not share it).
struct UdpPortInUse : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct UdpReceiverCounters {
    uint64_t datagrams = 0;  // handed to the handler
    uint64_t filtered = 0;   // dropped by the source filter
    uint64_t errors = 0;     // receive errors (the socket keeps receiving)
};

// payload, size, host receive time (ns since epoch).
using UdpHandler = std::function<void(const uint8_t*, size_t, uint64_t)>;

class UdpReceiver {
public:
    // Opens and binds at once; throws std::runtime_error "udp BIND:PORT: reason" (UdpPortInUse
    // when another socket holds the port).
    UdpReceiver(boost::asio::io_context& io, const UdpReceiverOptions& options, UdpHandler handler);
    ~UdpReceiver();
    UdpReceiver(const UdpReceiver&) = delete;
    UdpReceiver& operator=(const UdpReceiver&) = delete;

    uint16_t port() const;
    // What the kernel granted (Linux reports twice the usable size, as getsockopt does).
    int receive_buffer_granted() const;
    bool receive_buffer_short() const;  // granted less than asked: raise net.core.rmem_max
    const UdpReceiverCounters& counters() const;  // read on the io thread
    void close();                                 // call on the io thread

private:
    struct State;
    std::shared_ptr<State> state_;
};

}  // namespace persontrack::io
