// Non-blocking UDP sends from the pipeline thread: one socket per address family.
#include "persontrack/output/udp_publisher.h"

#include <boost/asio/ip/multicast.hpp>
#include <boost/asio/ip/udp.hpp>
#include <optional>
#include <stdexcept>

#include "persontrack/output/endpoint.h"

namespace persontrack::output {
namespace asio = boost::asio;
using asio::ip::udp;

struct UdpPublisher::Sockets {
    asio::io_context io;  // never run: sockets are used synchronously and non-blocking
    std::optional<udp::socket> v4, v6;
    std::vector<udp::endpoint> targets;

    udp::socket& open(bool v6_family, int ttl) {
        auto& s = v6_family ? v6 : v4;
        if (!s) {
            s.emplace(io, v6_family ? udp::v6() : udp::v4());
            s->non_blocking(true);
            boost::system::error_code ignored;
            s->set_option(asio::ip::multicast::hops(ttl), ignored);
        }
        return *s;
    }
};

UdpPublisher::UdpPublisher(const UdpPublisherOptions& options)
    : sockets_(std::make_unique<Sockets>()), options_(options) {
    for (const auto& d : options.destinations) {
        std::string host;
        int port = 0;
        boost::system::error_code ec;
        if (!split_host_port(d, host, port))
            throw std::runtime_error("udp destination " + d + ": expected HOST:PORT");
        const auto addr = asio::ip::make_address(host, ec);
        if (ec) throw std::runtime_error("udp destination " + d + ": not an IP address");
        sockets_->open(addr.is_v6(), options.multicast_ttl);
        sockets_->targets.emplace_back(addr, static_cast<uint16_t>(port));
    }
}

UdpPublisher::~UdpPublisher() = default;

bool UdpPublisher::empty() const { return sockets_->targets.empty(); }

void UdpPublisher::send_datagram(const std::string& text) {
    for (const auto& t : sockets_->targets) {
        auto& s = t.address().is_v6() ? *sockets_->v6 : *sockets_->v4;
        boost::system::error_code ec;
        s.send_to(asio::buffer(text), t, 0, ec);
        if (ec)
            ++counters_.send_errors;
        else
            ++counters_.datagrams;
    }
}

void UdpPublisher::send_frame(const perception::FrameResult& result, uint64_t host_time_ns,
                              double latency_ms) {
    if (empty()) return;
    auto lines = split_tracks_lines(result, host_time_ns, latency_ms, options_.max_datagram_bytes);
    if (lines.size() > 1) ++counters_.split_frames;
    for (auto& l : lines) {
        l.push_back('\n');
        if (l.size() > options_.max_datagram_bytes) {
            ++counters_.oversize;
            continue;
        }
        send_datagram(l);
    }
}

void UdpPublisher::send_line(const std::string& line) {
    if (empty()) return;
    if (line.size() + 1 > options_.max_datagram_bytes) {
        ++counters_.oversize;
        return;
    }
    send_datagram(line + "\n");
}

}  // namespace persontrack::output
