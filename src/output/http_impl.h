// Internal: the HTTP server's shared state (http_server.cpp) and its WebSocket viewers
// (http_viewer.cpp). Everything but the atomics, `latest` and `metrics` is touched by the
// server's own thread only.
#pragma once

#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "persontrack/output/http_server.h"

namespace persontrack::output {

namespace beast = boost::beast;
namespace http = boost::beast::http;
namespace websocket = boost::beast::websocket;
using tcp = boost::asio::ip::tcp;
using Frame = std::shared_ptr<const std::string>;
using Request = http::request<http::string_body>;

class Viewer;

struct HttpServer::Impl {
    HttpServerOptions options;
    std::string page;
    boost::asio::io_context io;  // first: destroyed last, after the handlers holding sessions
    tcp::acceptor acceptor{io};
    std::thread thread;
    uint16_t port = 0;

    std::mutex mutex;  // guards latest and metrics
    Frame latest;
    std::string metrics;
    std::atomic<bool> fan_out_posted{false};

    std::vector<std::weak_ptr<Viewer>> viewers;  // server thread
    int connections = 0;                         // plain HTTP connections open (server thread)
    std::atomic<int> viewer_count{0};            // upgrades accepted and not yet closed

    std::atomic<uint64_t> requests{0}, pages{0}, metrics_served{0}, not_found{0}, bad_requests{0},
        refused{0}, viewers_accepted{0}, viewers_dropped_slow{0}, messages_ignored{0},
        frames_sent{0}, frames_skipped{0}, bytes_sent{0}, queued_bytes{0}, queued_bytes_max{0};

    void hold_bytes(size_t n);
    void release_bytes(size_t n) { queued_bytes -= n; }
    void accept_next();
    void fan_out();
    void close_all();
    // /ws upgrade: a viewer, or 503 over max_clients (the caller answers then).
    void start_viewer(tcp::socket socket, Request req);
};

// One WebSocket viewer: at most one frame on the wire and one waiting (the newest).
class Viewer : public std::enable_shared_from_this<Viewer> {
public:
    using Clock = std::chrono::steady_clock;
    Viewer(HttpServer::Impl& server, tcp::socket socket);
    void start(Request req);
    void offer(const Frame& f);  // server thread
    bool closed() const { return closed_; }
    void close();

private:
    void read_next();
    void send(Frame f);
    void on_sent(const beast::error_code& ec, size_t bytes);
    void send_when_due();
    void hold(Frame& slot, const Frame& f);

    HttpServer::Impl& server_;
    websocket::stream<beast::tcp_stream> ws_;
    beast::flat_buffer incoming_;
    boost::asio::steady_timer timer_;
    Frame sending_, waiting_;
    bool open_ = false, closed_ = false, timer_armed_ = false;
    Clock::time_point next_due_{}, send_started_{};
};

}  // namespace persontrack::output
