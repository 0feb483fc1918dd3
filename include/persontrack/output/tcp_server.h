// The track stream's TCP server: every client gets the greeting lines, then each published line,
// through its own bounded queue, so a client that does not read never slows the others.
#pragma once

#include <atomic>
#include <boost/asio/io_context.hpp>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace persontrack::output {

struct TcpServerOptions {
    std::string listen = "127.0.0.1:7600";  // HOST:PORT or [V6]:PORT; port 0 picks a free one
    int max_clients = 16;
    size_t queue_lines = 256;          // per client; lines beyond are dropped for that client
    size_t disconnect_dropped = 1000;  // lines lost in a row before the client is closed
    int send_buffer_bytes = 262144;    // SO_SNDBUF per client: bounds kernel memory per client
};

struct TcpServerCounters {
    std::atomic<uint64_t> accepted{0};
    std::atomic<uint64_t> refused{0};        // over max_clients
    std::atomic<uint64_t> dropped_lines{0};  // summed over clients
    std::atomic<uint64_t> slow_disconnects{0};
    std::atomic<int> clients{0};
    std::atomic<size_t> peak_queue{0};  // longest client queue seen, in lines
};

class TcpServer {
public:
    // Binds and listens at once; throws std::runtime_error "tcp listen HOST:PORT: reason".
    // greeting() is called on the server's io thread for each new client: the lines it gets
    // first (VERSION, then an ERROR line for each condition that holds now).
    using Greeting = std::function<std::vector<std::string>()>;
    TcpServer(boost::asio::io_context& io, const TcpServerOptions& options, Greeting greeting);
    ~TcpServer();
    TcpServer(const TcpServer&) = delete;
    TcpServer& operator=(const TcpServer&) = delete;

    uint16_t port() const;  // the bound port (useful with port 0)
    // Thread-safe: queues one line (without newline) for every client.
    void publish(std::string line);
    // Thread-safe: new queue limits for existing and future clients (SIGHUP).
    void set_limits(size_t queue_lines, size_t disconnect_dropped, int max_clients);
    // Thread-safe: stops accepting, lets clients drain what is queued, then closes them.
    void shutdown();
    const TcpServerCounters& counters() const;

private:
    struct State;
    std::shared_ptr<State> state_;
};

}  // namespace persontrack::output
