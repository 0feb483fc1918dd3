// Test helper: HTTP requests and a WebSocket viewer against the live view (Boost.Beast), each
// bounded by a timeout (asynchronous operations run with io_context::run_for), plus a raw
// socket for requests no well-behaved client sends.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <optional>
#include <string>

namespace pt_test {

namespace beast = boost::beast;
namespace http = boost::beast::http;
using tcp = boost::asio::ip::tcp;

struct HttpReply {
    int status = 0;  // 0: no answer within the timeout
    std::string body, content_type, policy;
};

inline HttpReply http_get(uint16_t port, const std::string& target,
                          http::verb verb = http::verb::get, double timeout_s = 10) {
    boost::asio::io_context io;
    beast::tcp_stream stream(io);
    HttpReply reply;
    http::request<http::string_body> req{verb, target, 11};
    req.set(http::field::host, "127.0.0.1");
    req.keep_alive(false);
    beast::flat_buffer buffer;
    http::response<http::string_body> res;
    stream.async_connect(
        tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), port),
        [&](const beast::error_code& ec) {
            if (ec) return;
            http::async_write(stream, req, [&](const beast::error_code& e, size_t) {
                if (e) return;
                http::async_read(stream, buffer, res, [&](const beast::error_code& r, size_t) {
                    if (!r) reply.status = res.result_int();
                });
            });
        });
    io.run_for(std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000)));
    if (reply.status) {
        reply.body = res.body();
        reply.content_type = std::string(res[http::field::content_type]);
        reply.policy = std::string(res["Content-Security-Policy"]);
    }
    return reply;
}

// A blocking socket with a receive timeout, for raw bytes (bad requests, a viewer that never
// reads after its handshake).
class RawClient {
public:
    explicit RawClient(uint16_t port, int rcvbuf = 0) {
        fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
        if (rcvbuf > 0) ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_port = htons(port);
        ::inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
        connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
        timeval tv{5, 0};
        ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    }
    ~RawClient() { ::close(fd_); }
    RawClient(const RawClient&) = delete;
    RawClient& operator=(const RawClient&) = delete;
    bool connected() const { return connected_; }
    bool send(const std::string& s) {
        return ::send(fd_, s.data(), s.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(s.size());
    }
    // Reads until `end` appears (or the peer closes, or 5 s pass); returns what came.
    std::string read_until(const std::string& end) {
        std::string got;
        char buf[4096];
        while (got.find(end) == std::string::npos) {
            const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
            if (n <= 0) break;
            got.append(buf, static_cast<size_t>(n));
        }
        return got;
    }

private:
    int fd_ = -1;
    bool connected_ = false;
};

inline const char* kUpgrade =
    "GET /ws HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
    "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n";

// A live-view viewer: connects to /ws and reads frames, each read bounded by a timeout.
class Viewer {
public:
    explicit Viewer(uint16_t port, double timeout_s = 10) : ws_(io_) {
        bool done = false;
        beast::get_lowest_layer(ws_).async_connect(
            tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), port),
            [&](const beast::error_code& ec) {
                if (ec) return;
                ws_.async_handshake(response_, "127.0.0.1", "/ws",
                                    [&](const beast::error_code& e) { done = !e; });
            });
        run(done, timeout_s);
        open_ = done;
    }
    bool open() const { return open_; }
    int handshake_status() const { return response_.result_int(); }
    // The next frame's text, or nothing on a timeout or a closed connection.
    std::optional<std::string> read(double timeout_s = 10) {
        if (!open_) return std::nullopt;
        bool done = false, failed = false;
        buffer_.clear();
        ws_.async_read(buffer_, [&](const beast::error_code& ec, size_t) {
            done = !ec;
            failed = bool(ec);
        });
        run(done, timeout_s, &failed);
        if (!done) {
            open_ = false;
            return std::nullopt;
        }
        return beast::buffers_to_string(buffer_.data());
    }
    bool write(const std::string& text) {
        bool done = false;
        ws_.async_write(boost::asio::buffer(text),
                        [&](const beast::error_code& ec, size_t) { done = !ec; });
        run(done, 5);
        return done;
    }

private:
    void run(bool& done, double timeout_s, bool* failed = nullptr) {
        const auto end =
            std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
        io_.restart();
        while (!done && !(failed && *failed) && std::chrono::steady_clock::now() < end)
            io_.run_for(std::chrono::milliseconds(20));
    }

    boost::asio::io_context io_;
    beast::websocket::stream<beast::tcp_stream> ws_;
    beast::websocket::response_type response_;
    beast::flat_buffer buffer_;
    bool open_ = false;
};

}  // namespace pt_test
