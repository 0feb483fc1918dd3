// The live view's HTTP server (docs/live-view.md): GET / the embedded page, GET /metrics the
// Prometheus text, /ws a WebSocket pushing the newest frame to each viewer at most max_fps times a
// second. Its own thread; a viewer that does not read gets fewer frames (the newest wins, never a
// queue) and never slows the publisher or the other viewers. Read-only: what viewers send is
// discarded.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

namespace persontrack::output {

struct HttpServerOptions {
    std::string listen;           // HOST:PORT or [V6]:PORT; port 0 picks a free one
    int max_fps = 10;             // frames a second per viewer, at most
    int max_clients = 8;          // WebSocket viewers; more are refused with 503
    double stall_timeout_s = 10;  // a viewer whose frame has not gone out for this long is closed
    int send_buffer_bytes = 262144;  // SO_SNDBUF per connection: bounds kernel memory per viewer
};

// A copy of the server's counters; `queued_bytes` is what viewers hold now (the frame being sent
// and the one waiting, per viewer), `queued_bytes_max` the most it ever was.
struct HttpCounters {
    uint64_t requests = 0, pages = 0, metrics = 0, not_found = 0, bad_requests = 0;
    uint64_t refused = 0;  // viewers over max_clients (503) and connections over the cap
    uint64_t viewers_accepted = 0, viewers_dropped_slow = 0, messages_ignored = 0;
    uint64_t frames_sent = 0, frames_skipped = 0, bytes_sent = 0;
    uint64_t queued_bytes = 0, queued_bytes_max = 0;
    int viewers = 0;
};

class HttpServer {
public:
    // Binds, listens and starts its thread; throws std::runtime_error "http listen HOST:PORT: why".
    HttpServer(const HttpServerOptions& options, std::string page);
    ~HttpServer();
    HttpServer(const HttpServer&) = delete;
    HttpServer& operator=(const HttpServer&) = delete;

    uint16_t port() const;
    int max_fps() const;
    bool has_viewers() const;  // a WebSocket viewer is connected: frames are wanted
    // Thread-safe, never blocks: the frame every viewer gets next (an older unsent one is
    // replaced).
    void publish_frame(std::string json);
    // Thread-safe: the daemon's part of GET /metrics (the server appends its own counters).
    void set_metrics(std::string text);
    HttpCounters counters() const;

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
};

// The server's counters as Prometheus text (persontrack_http_*), appended to GET /metrics.
std::string http_metrics_text(const HttpCounters& c);

}  // namespace persontrack::output
