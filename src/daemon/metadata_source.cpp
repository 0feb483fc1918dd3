// Metadata over HTTP with Boost.Beast (one synchronous request with a deadline), or from a file.
#include "persontrack/daemon/metadata_source.h"

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <chrono>
#include <filesystem>

#include "persontrack/ouster/metadata.h"
#include "persontrack/output/endpoint.h"

namespace persontrack::daemon {
namespace beast = boost::beast;
namespace http = beast::http;
namespace asio = boost::asio;

std::string fetch_sensor_metadata(const std::string& host, double timeout_s, int port) {
    const std::string target = "/api/v1/sensor/metadata";
    const std::string where = "http://" + host + ":" + std::to_string(port) + target;
    try {
        asio::io_context io;
        asio::ip::tcp::resolver resolver(io);
        beast::tcp_stream stream(io);
        const auto deadline = std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000));
        stream.expires_after(deadline);
        stream.connect(resolver.resolve(host, std::to_string(port)));
        http::request<http::empty_body> req{http::verb::get, target, 11};
        req.set(http::field::host, host);
        req.set(http::field::user_agent, "persontrackd");
        http::write(stream, req);
        beast::flat_buffer buffer;
        http::response_parser<http::string_body> parser;
        parser.body_limit(8 * 1024 * 1024);  // metadata is ~20 kB; bound what a bad peer sends
        http::read(stream, buffer, parser);
        auto res = parser.release();
        beast::error_code ignored;
        stream.socket().shutdown(asio::ip::tcp::socket::shutdown_both, ignored);
        if (res.result() != http::status::ok)
            throw MetadataSourceError(where + ": HTTP " + std::to_string(res.result_int()) + " " +
                                          std::string(res.reason()),
                                      kExitIoErr);
        return res.body();
    } catch (const MetadataSourceError&) {
        throw;
    } catch (const std::exception& e) {
        throw MetadataSourceError(where + ": " + e.what(), kExitIoErr);
    }
}

ouster::SensorInfo obtain_metadata(const SensorConfig& sensor, std::string& from) {
    std::string http_error;
    if (!sensor.host.empty()) {
        std::string host = sensor.host;
        int port = 80;
        std::string h;
        if (output::split_host_port(sensor.host, h, port)) host = h;
        const std::string url = "http://" + sensor.host + "/api/v1/sensor/metadata";
        int code = kExitIoErr;
        try {
            const std::string text = fetch_sensor_metadata(host, sensor.http_timeout_s, port);
            code = kExitDataErr;  // the sensor answered; what it sent must parse
            from = url;
            return ouster::parse_metadata(text);
        } catch (const MetadataSourceError& e) {
            http_error = e.what();
        } catch (const std::exception& e) {
            http_error = url + ": " + e.what();
        }
        if (!std::filesystem::exists(sensor.metadata))
            throw MetadataSourceError(http_error + " (and no file " + sensor.metadata + ")", code);
    }
    try {
        from = sensor.metadata + (http_error.empty() ? "" : " (sensor: " + http_error + ")");
        return ouster::load_metadata(sensor.metadata);
    } catch (const std::exception& e) {
        throw MetadataSourceError(e.what());
    }
}

}  // namespace persontrack::daemon
