// Asio UDP receive loop: one buffer, one outstanding receive, handler called in place, so the
// receive path never queues or blocks.
#include "persontrack/io/udp_receiver.h"

#include <boost/asio/ip/multicast.hpp>
#include <boost/asio/ip/udp.hpp>
#include <boost/asio/ip/v6_only.hpp>
#include <chrono>
#include <stdexcept>
#include <vector>

namespace persontrack::io {
namespace asio = boost::asio;
using asio::ip::udp;

namespace {

uint64_t now_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::system_clock::now().time_since_epoch())
        .count();
}

// IPv4 senders show up as ::ffff:a.b.c.d on a dual-stack socket.
asio::ip::address plain(const asio::ip::address& a) {
    if (a.is_v6() && a.to_v6().is_v4_mapped())
        return asio::ip::make_address_v4(asio::ip::v4_mapped, a.to_v6());
    return a;
}

}  // namespace

struct UdpReceiver::State : std::enable_shared_from_this<UdpReceiver::State> {
    udp::socket socket;
    UdpHandler handler;
    std::vector<uint8_t> buffer = std::vector<uint8_t>(65536);
    udp::endpoint sender;
    bool filter = false;
    asio::ip::address filter_addr;
    int asked = 0, granted = 0;
    UdpReceiverCounters counters;

    State(asio::io_context& io, UdpHandler h) : socket(io), handler(std::move(h)) {}

    void receive() {
        socket.async_receive_from(
            asio::buffer(buffer), sender,
            [self = shared_from_this()](boost::system::error_code ec, size_t n) {
                if (ec == asio::error::operation_aborted || !self->socket.is_open()) return;
                if (ec) {
                    ++self->counters.errors;
                } else if (self->filter && plain(self->sender.address()) != self->filter_addr) {
                    ++self->counters.filtered;
                } else {
                    ++self->counters.datagrams;
                    self->handler(self->buffer.data(), n, now_ns());
                }
                self->receive();
            });
    }
};

UdpReceiver::UdpReceiver(asio::io_context& io, const UdpReceiverOptions& o, UdpHandler handler)
    : state_(std::make_shared<State>(io, std::move(handler))) {
    const std::string where = "udp " + o.bind + ":" + std::to_string(o.port);
    auto fail = [&](const std::string& what) { throw std::runtime_error(where + ": " + what); };
    boost::system::error_code ec;
    const auto bind_addr = asio::ip::make_address(o.bind, ec);
    if (ec) fail("bad bind address");
    if (!o.source_filter.empty()) {
        state_->filter_addr = plain(asio::ip::make_address(o.source_filter, ec));
        if (ec) fail("bad source_filter address '" + o.source_filter + "'");
        state_->filter = true;
    }
    auto& s = state_->socket;
    const udp::endpoint ep(bind_addr, static_cast<uint16_t>(o.port));
    s.open(ep.protocol(), ec);
    if (ec) fail(ec.message());
    if (bind_addr.is_v6()) s.set_option(asio::ip::v6_only(false), ec);  // also take IPv4
    if (o.reuse_port) s.set_option(udp::socket::reuse_address(true), ec);
    state_->asked = o.receive_buffer_bytes;
    s.set_option(asio::socket_base::receive_buffer_size(o.receive_buffer_bytes), ec);
    asio::socket_base::receive_buffer_size got;
    s.get_option(got, ec);
    state_->granted = ec ? 0 : got.value();
    s.bind(ep, ec);
    if (ec == asio::error::address_in_use)
        throw UdpPortInUse(where + ": port " + std::to_string(o.port) +
                           " is already in use by another socket");
    if (ec) fail(ec.message());
    if (!o.multicast_group.empty()) {
        const auto group = asio::ip::make_address(o.multicast_group, ec);
        if (ec || !group.is_multicast())
            fail("'" + o.multicast_group + "' is not a multicast group");
        s.set_option(asio::ip::multicast::join_group(group), ec);
        if (ec) fail("join " + o.multicast_group + ": " + ec.message());
    }
    state_->receive();
}

UdpReceiver::~UdpReceiver() {
    boost::system::error_code ignored;
    state_->socket.close(ignored);
}

uint16_t UdpReceiver::port() const {
    boost::system::error_code ec;
    return state_->socket.local_endpoint(ec).port();
}

int UdpReceiver::receive_buffer_granted() const { return state_->granted; }

// Linux doubles the value it stores (bookkeeping overhead) and reports the doubled value.
bool UdpReceiver::receive_buffer_short() const { return state_->granted < state_->asked; }

const UdpReceiverCounters& UdpReceiver::counters() const { return state_->counters; }

void UdpReceiver::close() {
    boost::system::error_code ignored;
    state_->socket.close(ignored);
}

}  // namespace persontrack::io
