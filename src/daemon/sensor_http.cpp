// One HTTP request to the sensor with Boost.Beast: connect, write, read, all within a deadline.
#include "persontrack/daemon/sensor_http.h"

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "persontrack/output/endpoint.h"

namespace persontrack::daemon {
namespace beast = boost::beast;
namespace http = beast::http;
namespace asio = boost::asio;

namespace {

std::string seconds_text(double s) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", s);
    return buf;
}

// Control characters would break the one-line log: shown as spaces; long text is cut.
std::string one_line(const std::string& s, size_t max = 200) {
    std::string out;
    for (char ch : s) {
        if (out.size() >= max) return out + "...";
        out += static_cast<unsigned char>(ch) < 0x20 ? ' ' : ch;
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    return out;
}

// Beast's stream deadline holds for asynchronous operations only: each step is started and
// run to completion here, under one deadline for the whole exchange.
template <typename Start>
void run_step(asio::io_context& io, Start start) {
    beast::error_code ec;
    start([&ec](beast::error_code e, auto&&...) { ec = e; });
    io.restart();
    io.run();
    if (ec) throw beast::system_error(ec);
}

HttpReply exchange(const SensorAddress& a, const std::string& method, const std::string& target,
                   const std::string& body, double timeout_s) {
    asio::io_context io;
    asio::ip::tcp::resolver resolver(io);
    beast::tcp_stream stream(io);
    const auto endpoints = resolver.resolve(a.host, std::to_string(a.port));
    stream.expires_after(std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000)));
    run_step(io, [&](auto done) { stream.async_connect(endpoints, done); });
    const bool post = method == "POST";
    http::request<http::string_body> req{post ? http::verb::post : http::verb::get, target, 11};
    req.set(http::field::host, a.host.find(':') == std::string::npos ? a.host : "[" + a.host + "]");
    req.set(http::field::user_agent, "persontrack");
    if (post) {
        req.set(http::field::content_type, "application/json");
        req.body() = body;
        req.prepare_payload();
    }
    run_step(io, [&](auto done) { http::async_write(stream, req, done); });
    beast::flat_buffer buffer;
    http::response_parser<http::string_body> parser;
    parser.body_limit(8 * 1024 * 1024);  // metadata is ~20 kB; bound what a bad peer sends
    run_step(io, [&](auto done) { http::async_read(stream, buffer, parser, done); });
    auto res = parser.release();
    beast::error_code ignored;
    stream.socket().shutdown(asio::ip::tcp::socket::shutdown_both, ignored);
    return {static_cast<int>(res.result_int()), std::string(res.reason()), res.body()};
}

std::string checked(const SensorAddress& a, const std::string& target, const HttpReply& r) {
    if (r.status >= 200 && r.status < 300) return r.body;
    const std::string msg = reply_message(r.body);
    throw SensorHttpError(a.url(target) + ": HTTP " + std::to_string(r.status) + " " + r.reason +
                          (msg.empty() ? "" : ": " + msg));
}

}  // namespace

std::string SensorAddress::url(const std::string& target) const {
    const std::string h = host.find(':') == std::string::npos ? host : "[" + host + "]";
    return "http://" + h + (port == 80 ? "" : ":" + std::to_string(port)) + target;
}

SensorAddress parse_sensor_address(const std::string& text) {
    SensorAddress a;
    std::string h;
    int port = 80;
    if (output::split_host_port(text, h, port) && port > 0) {
        a.host = h;
        a.port = port;
    } else if (text.size() > 2 && text.front() == '[' && text.back() == ']') {
        a.host = text.substr(1, text.size() - 2);
    } else {
        a.host = text;
    }
    return a;
}

HttpReply http_request(const SensorAddress& a, const std::string& method, const std::string& target,
                       const std::string& body, double timeout_s) {
    try {
        return exchange(a, method, target, body, timeout_s);
    } catch (const beast::system_error& e) {
        if (e.code() == beast::error::timeout)
            throw SensorHttpError(a.url(target) + ": no answer within " + seconds_text(timeout_s) +
                                  " s (timeout)");
        throw SensorHttpError(a.url(target) + ": " + e.code().message());
    } catch (const std::exception& e) {
        throw SensorHttpError(a.url(target) + ": " + e.what());
    }
}

std::string reply_message(const std::string& body) {
    const auto j = nlohmann::json::parse(body, nullptr, false);
    if (j.is_object()) {
        for (const char* key : {"error", "message", "description"}) {
            const auto it = j.find(key);
            if (it == j.end()) continue;
            if (it->is_string()) return one_line(it->get<std::string>());
            if (it->is_object()) {
                if (auto d = it->find("description"); d != it->end() && d->is_string())
                    return one_line(d->get<std::string>());
                if (auto t = it->find("title"); t != it->end() && t->is_string())
                    return one_line(t->get<std::string>());
            }
            return one_line(it->dump());
        }
    }
    if (j.is_string()) return one_line(j.get<std::string>());
    return one_line(body);
}

std::string http_get(const SensorAddress& a, const std::string& target, double timeout_s) {
    return checked(a, target, http_request(a, "GET", target, "", timeout_s));
}

std::string http_post(const SensorAddress& a, const std::string& target,
                      const std::string& json_body, double timeout_s) {
    return checked(a, target, http_request(a, "POST", target, json_body, timeout_s));
}

}  // namespace persontrack::daemon
