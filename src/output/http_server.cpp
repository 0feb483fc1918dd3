// The live view's HTTP server (http_server.h): the acceptor, plain HTTP requests (/, /metrics,
// 404, 400) and the /ws upgrade handed to a Viewer (http_viewer.cpp).
#include <algorithm>
#include <boost/asio/post.hpp>
#include <optional>
#include <stdexcept>

#include "http_impl.h"
#include "persontrack/output/endpoint.h"

namespace persontrack::output {
namespace {

constexpr int kMaxConnections = 64;  // plain HTTP connections at once; more are closed, counted
constexpr auto kIdle = std::chrono::seconds(10);

// Strict enough for a browser and a scraper; the page loads nothing from elsewhere.
constexpr const char* kPagePolicy =
    "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; "
    "connect-src 'self'; img-src data:";

using Response = http::response<http::string_body>;

Response respond(const Request& req, http::status status, std::string body, const char* type) {
    Response res{status, req.version()};
    res.set(http::field::server, "persontrack");
    res.set(http::field::content_type, type);
    res.set(http::field::cache_control, "no-store");
    res.set("X-Content-Type-Options", "nosniff");
    res.keep_alive(req.keep_alive());
    res.body() = std::move(body);
    res.prepare_payload();
    return res;
}

// One plain HTTP connection: requests in turn until the peer closes, idles or sends garbage.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
public:
    HttpSession(HttpServer::Impl& server, tcp::socket socket)
        : server_(server), stream_(std::move(socket)) {}
    ~HttpSession() = default;

    void read_next() {
        parser_.emplace();
        parser_->header_limit(8192);
        parser_->body_limit(4096);  // nothing here takes a body
        stream_.expires_after(kIdle);
        auto self = shared_from_this();
        http::async_read(stream_, buffer_, *parser_,
                         [self](const beast::error_code& ec, size_t) { self->on_read(ec); });
    }

    void done() { --server_.connections; }

private:
    void on_read(const beast::error_code& ec) {
        if (ec == http::error::end_of_stream || ec == beast::error::timeout ||
            ec == boost::asio::error::operation_aborted || ec == boost::asio::error::eof ||
            ec == boost::asio::error::connection_reset) {
            finish();
            return;
        }
        ++server_.requests;
        if (ec) {  // not HTTP, or headers too long: answered 400 and closed
            ++server_.bad_requests;
            Request bare;
            bare.version(11);
            bare.keep_alive(false);
            write(respond(bare, http::status::bad_request, "bad request\n", "text/plain"));
            return;
        }
        Request req = parser_->release();
        if (websocket::is_upgrade(req) && req.target() == "/ws") {
            stream_.expires_never();
            server_.start_viewer(stream_.release_socket(), std::move(req));
            finish();  // the socket is the viewer's now (or gets the 503)
            return;
        }
        write(answer(req));
    }

    Response answer(const Request& req) {
        if (req.method() != http::verb::get && req.method() != http::verb::head) {
            ++server_.bad_requests;
            return respond(req, http::status::method_not_allowed, "read-only: GET only\n",
                           "text/plain");
        }
        const auto target = req.target();
        if (target == "/" || target == "/index.html") {
            ++server_.pages;
            Response res = respond(req, http::status::ok, server_.page, "text/html; charset=utf-8");
            res.set("Content-Security-Policy", kPagePolicy);
            return res;
        }
        if (target == "/metrics") {
            ++server_.metrics_served;
            std::string text;
            {
                std::lock_guard<std::mutex> lock(server_.mutex);
                text = server_.metrics;
            }
            text += http_metrics_text(counters_of(server_));
            return respond(req, http::status::ok, std::move(text),
                           "text/plain; version=0.0.4; charset=utf-8");
        }
        ++server_.not_found;
        return respond(req, http::status::not_found, "not found\n", "text/plain");
    }

    void write(Response res) {
        response_ = std::make_shared<Response>(std::move(res));
        auto self = shared_from_this();
        http::async_write(stream_, *response_, [self](const beast::error_code& ec, size_t) {
            if (ec || !self->response_->keep_alive()) {
                beast::error_code ignored;
                self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
                self->finish();
                return;
            }
            self->read_next();
        });
    }

    void finish() {
        if (finished_) return;
        finished_ = true;
        done();
    }

public:
    static HttpCounters counters_of(HttpServer::Impl& s);

private:
    HttpServer::Impl& server_;
    beast::tcp_stream stream_;
    beast::flat_buffer buffer_;
    std::optional<http::request_parser<http::string_body>> parser_;
    std::shared_ptr<Response> response_;
    bool finished_ = false;
};

HttpCounters HttpSession::counters_of(HttpServer::Impl& s) {
    HttpCounters c;
    c.requests = s.requests;
    c.pages = s.pages;
    c.metrics = s.metrics_served;
    c.not_found = s.not_found;
    c.bad_requests = s.bad_requests;
    c.refused = s.refused;
    c.viewers_accepted = s.viewers_accepted;
    c.viewers_dropped_slow = s.viewers_dropped_slow;
    c.messages_ignored = s.messages_ignored;
    c.frames_sent = s.frames_sent;
    c.frames_skipped = s.frames_skipped;
    c.bytes_sent = s.bytes_sent;
    c.queued_bytes = s.queued_bytes;
    c.queued_bytes_max = s.queued_bytes_max;
    c.viewers = s.viewer_count;
    return c;
}

tcp::endpoint endpoint_of(const std::string& listen) {
    std::string host;
    int port = 0;
    if (!split_host_port(listen, host, port))
        throw std::runtime_error("http listen " + listen + ": expected HOST:PORT");
    boost::system::error_code ec;
    const auto address = boost::asio::ip::make_address(host, ec);
    if (ec) throw std::runtime_error("http listen " + listen + ": not an IP address");
    return {address, static_cast<uint16_t>(port)};
}

}  // namespace

void HttpServer::Impl::hold_bytes(size_t n) {
    const uint64_t now = queued_bytes += n;
    uint64_t seen = queued_bytes_max;
    while (now > seen && !queued_bytes_max.compare_exchange_weak(seen, now)) {
    }
}

void HttpServer::Impl::accept_next() {
    acceptor.async_accept([this](const beast::error_code& ec, tcp::socket socket) {
        if (ec == boost::asio::error::operation_aborted || !acceptor.is_open()) return;
        if (!ec) {
            if (connections >= kMaxConnections) {
                ++refused;
                beast::error_code ignored;
                socket.close(ignored);
            } else {
                beast::error_code ignored;
                socket.set_option(
                    boost::asio::socket_base::send_buffer_size(options.send_buffer_bytes), ignored);
                socket.set_option(tcp::no_delay(true), ignored);
                ++connections;
                std::make_shared<HttpSession>(*this, std::move(socket))->read_next();
            }
        }
        accept_next();
    });
}

void HttpServer::Impl::start_viewer(tcp::socket socket, Request req) {
    if (viewer_count >= options.max_clients) {
        ++refused;
        auto res = std::make_shared<Response>(
            respond(req, http::status::service_unavailable, "too many viewers\n", "text/plain"));
        res->keep_alive(false);
        auto stream = std::make_shared<beast::tcp_stream>(std::move(socket));
        stream->expires_after(kIdle);
        http::async_write(*stream, *res, [stream, res](const beast::error_code&, size_t) {
            beast::error_code ignored;
            stream->socket().shutdown(tcp::socket::shutdown_both, ignored);
        });
        return;
    }
    ++viewer_count;
    std::make_shared<Viewer>(*this, std::move(socket))->start(std::move(req));
}

void HttpServer::Impl::fan_out() {
    fan_out_posted = false;
    Frame f;
    {
        std::lock_guard<std::mutex> lock(mutex);
        f = latest;
    }
    size_t kept = 0;
    for (auto& w : viewers) {
        auto v = w.lock();
        if (!v || v->closed()) continue;
        v->offer(f);
        if (!v->closed()) viewers[kept++] = w;
    }
    viewers.resize(kept);
}

void HttpServer::Impl::close_all() {
    beast::error_code ignored;
    acceptor.close(ignored);
    for (auto& w : viewers)
        if (auto v = w.lock()) v->close();
    viewers.clear();
}

HttpServer::HttpServer(const HttpServerOptions& options, std::string page)
    : impl_(std::make_unique<Impl>()) {
    Impl& s = *impl_;
    s.options = options;
    s.options.max_fps = std::max(1, options.max_fps);
    s.page = std::move(page);
    const tcp::endpoint at = endpoint_of(options.listen);
    try {
        s.acceptor.open(at.protocol());
        s.acceptor.set_option(tcp::acceptor::reuse_address(true));
        s.acceptor.bind(at);
        s.acceptor.listen();
        s.port = s.acceptor.local_endpoint().port();
    } catch (const boost::system::system_error& e) {
        throw std::runtime_error("http listen " + options.listen + ": " + e.code().message());
    }
    s.accept_next();
    s.thread = std::thread([&s] { s.io.run(); });
}

HttpServer::~HttpServer() {
    Impl& s = *impl_;
    boost::asio::post(s.io, [&s] {
        s.close_all();
        s.io.stop();
    });
    if (s.thread.joinable()) s.thread.join();
}

uint16_t HttpServer::port() const { return impl_->port; }
int HttpServer::max_fps() const { return impl_->options.max_fps; }
bool HttpServer::has_viewers() const { return impl_->viewer_count > 0; }

void HttpServer::publish_frame(std::string json) {
    Impl& s = *impl_;
    {
        std::lock_guard<std::mutex> lock(s.mutex);
        s.latest = std::make_shared<const std::string>(std::move(json));
    }
    if (!s.fan_out_posted.exchange(true)) boost::asio::post(s.io, [&s] { s.fan_out(); });
}

void HttpServer::set_metrics(std::string text) {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->metrics = std::move(text);
}

HttpCounters HttpServer::counters() const { return HttpSession::counters_of(*impl_); }

}  // namespace persontrack::output
