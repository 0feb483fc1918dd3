// TCP fan-out on one io_context: per-client queues of shared lines, gathered writes, and a
// discarding reader so a closed client is noticed even when no line is being written.
#include "persontrack/output/tcp_server.h"

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/write.hpp>
#include <chrono>
#include <deque>
#include <list>
#include <stdexcept>
#include <vector>

#include "persontrack/output/endpoint.h"
#include "persontrack/output/track_json.h"

namespace persontrack::output {
namespace asio = boost::asio;
using asio::ip::tcp;
using Line = std::shared_ptr<const std::string>;

namespace {

uint64_t now_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::system_clock::now().time_since_epoch())
        .count();
}

Line make_line(std::string text) {
    text.push_back('\n');
    return std::make_shared<const std::string>(std::move(text));
}

constexpr size_t kMaxGather = 64;  // lines per write call

}  // namespace

struct Client : std::enable_shared_from_this<Client> {
    tcp::socket socket;
    std::deque<Line> queue;
    std::vector<asio::const_buffer> gather;
    size_t in_flight = 0;  // lines of the write under way
    bool writing = false;
    bool closing = false;
    bool closed = false;
    uint64_t dropped_total = 0;
    uint64_t dropped_in_row = 0;
    bool notice_pending = false;
    char read_buf[256];

    explicit Client(tcp::socket s) : socket(std::move(s)) {}
};

struct TcpServer::State : std::enable_shared_from_this<TcpServer::State> {
    asio::io_context& io;
    tcp::acceptor acceptor;
    TcpServerOptions options;
    TcpServer::Greeting greeting;
    std::list<std::shared_ptr<Client>> clients;
    TcpServerCounters counters;
    bool stopping = false;

    State(asio::io_context& ctx, const TcpServerOptions& o, TcpServer::Greeting g)
        : io(ctx), acceptor(ctx), options(o), greeting(std::move(g)) {}

    void start() {
        std::string host;
        int port = 0;
        if (!split_host_port(options.listen, host, port))
            throw std::runtime_error("tcp listen " + options.listen + ": expected HOST:PORT");
        boost::system::error_code ec;
        const auto addr = asio::ip::make_address(host, ec);
        if (ec) throw std::runtime_error("tcp listen " + options.listen + ": bad address");
        const tcp::endpoint ep(addr, static_cast<uint16_t>(port));
        acceptor.open(ep.protocol(), ec);
        if (!ec) acceptor.set_option(tcp::acceptor::reuse_address(true), ec);
        if (!ec) acceptor.bind(ep, ec);
        if (!ec) acceptor.listen(asio::socket_base::max_listen_connections, ec);
        if (ec) throw std::runtime_error("tcp listen " + options.listen + ": " + ec.message());
        accept();
    }

    void accept() {
        acceptor.async_accept(
            [self = shared_from_this()](boost::system::error_code ec, tcp::socket s) {
                if (ec || self->stopping) return;
                if (static_cast<int>(self->clients.size()) >= self->options.max_clients) {
                    ++self->counters.refused;
                    auto line =
                        make_line(error_line("too many clients (max_clients " +
                                                 std::to_string(self->options.max_clients) + ")",
                                             now_ns()));
                    boost::system::error_code ignored;
                    asio::write(s, asio::buffer(*line), ignored);  // tiny; fits the socket buffer
                    s.close(ignored);
                } else {
                    boost::system::error_code ignored;
                    s.set_option(tcp::no_delay(true), ignored);
                    if (self->options.send_buffer_bytes > 0)
                        s.set_option(
                            asio::socket_base::send_buffer_size(self->options.send_buffer_bytes),
                            ignored);
                    auto c = std::make_shared<Client>(std::move(s));
                    self->clients.push_back(c);
                    ++self->counters.accepted;
                    self->counters.clients = static_cast<int>(self->clients.size());
                    if (self->greeting)
                        for (auto& g : self->greeting())
                            c->queue.push_back(make_line(std::move(g)));
                    self->read(c);
                    self->write(c);
                }
                self->accept();
            });
    }

    // Clients never send anything we need; reading only tells us when they go away.
    void read(const std::shared_ptr<Client>& c) {
        c->socket.async_read_some(
            asio::buffer(c->read_buf),
            [self = shared_from_this(), c](boost::system::error_code ec, size_t) {
                if (ec) {
                    self->drop_client(c);
                    return;
                }
                self->read(c);
            });
    }

    void write(const std::shared_ptr<Client>& c) {
        if (c->writing || c->closed) return;
        if (c->queue.empty()) {
            if (c->closing) finish(c);
            return;
        }
        c->gather.clear();
        c->in_flight = std::min(c->queue.size(), kMaxGather);
        for (size_t i = 0; i < c->in_flight; ++i) c->gather.push_back(asio::buffer(*c->queue[i]));
        c->writing = true;
        asio::async_write(c->socket, c->gather,
                          [self = shared_from_this(), c](boost::system::error_code ec, size_t) {
                              c->writing = false;
                              if (ec) {
                                  self->drop_client(c);
                                  return;
                              }
                              c->queue.erase(c->queue.begin(), c->queue.begin() + c->in_flight);
                              self->write(c);
                          });
    }

    void enqueue(const std::shared_ptr<Client>& c, const Line& line) {
        if (c->closing || c->closed) return;
        if (c->queue.size() >= options.queue_lines) {
            ++c->dropped_total;
            ++c->dropped_in_row;
            ++counters.dropped_lines;
            c->notice_pending = true;
            if (c->dropped_in_row >= options.disconnect_dropped) {
                ++counters.slow_disconnects;
                drop_client(c);
            }
            return;
        }
        if (c->notice_pending) {  // one line over the bound, so the client learns what it lost
            c->queue.push_back(make_line(
                error_line("client too slow: " + std::to_string(c->dropped_in_row) +
                               " lines dropped (" + std::to_string(c->dropped_total) + " in all)",
                           now_ns())));
            c->notice_pending = false;
        }
        c->dropped_in_row = 0;
        c->queue.push_back(line);
        if (c->queue.size() > counters.peak_queue) counters.peak_queue = c->queue.size();
        write(c);
    }

    void finish(const std::shared_ptr<Client>& c) {
        boost::system::error_code ignored;
        c->socket.shutdown(tcp::socket::shutdown_send, ignored);  // FIN after the last line
        drop_client(c);
    }

    void drop_client(const std::shared_ptr<Client>& c) {
        if (c->closed) return;
        c->closed = true;
        boost::system::error_code ignored;
        c->socket.close(ignored);
        c->queue.clear();
        clients.remove(c);
        counters.clients = static_cast<int>(clients.size());
    }

    void stop() {
        stopping = true;
        boost::system::error_code ignored;
        acceptor.close(ignored);
        auto copy = clients;
        for (auto& c : copy) {
            c->closing = true;
            if (!c->writing) write(c);
        }
    }
};

TcpServer::TcpServer(asio::io_context& io, const TcpServerOptions& options, Greeting greeting)
    : state_(std::make_shared<State>(io, options, std::move(greeting))) {
    state_->start();
}

TcpServer::~TcpServer() {
    // Handlers hold the state alive; closing the acceptor lets them finish.
    asio::post(state_->io, [s = state_] { s->stop(); });
}

uint16_t TcpServer::port() const {
    boost::system::error_code ec;
    return state_->acceptor.local_endpoint(ec).port();
}

void TcpServer::publish(std::string line) {
    auto shared = make_line(std::move(line));
    asio::post(state_->io, [s = state_, shared] {
        auto copy = s->clients;  // enqueue may drop a client from the list
        for (auto& c : copy) s->enqueue(c, shared);
    });
}

void TcpServer::set_limits(size_t queue_lines, size_t disconnect_dropped, int max_clients) {
    asio::post(state_->io, [s = state_, queue_lines, disconnect_dropped, max_clients] {
        s->options.queue_lines = queue_lines;
        s->options.disconnect_dropped = disconnect_dropped;
        s->options.max_clients = max_clients;
    });
}

void TcpServer::shutdown() {
    asio::post(state_->io, [s = state_] { s->stop(); });
}

const TcpServerCounters& TcpServer::counters() const { return state_->counters; }

}  // namespace persontrack::output
