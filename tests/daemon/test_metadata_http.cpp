// persontrackd fetching its metadata from the sensor's HTTP API (sensor.host), against a tiny
// in-test HTTP server: a real sensor's JSON is used; 404, garbage and an unreachable sensor end
// the daemon with one plain error line and a distinct exit code; a file is the fallback.
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <catch2/catch.hpp>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "daemon/line_client.h"
#include "daemon/loopback_daemon.h"
#include "daemon/process.h"
#include "persontrack/exit_codes.h"
#include "support/paths.h"

namespace asio = boost::asio;
namespace http = boost::beast::http;
using asio::ip::tcp;

namespace {

// Answers every request with one fixed status and body; remembers the request targets.
class MiniHttp {
public:
    MiniHttp(http::status status, std::string body)
        : status_(status),
          body_(std::move(body)),
          acceptor_(io_, {asio::ip::make_address("127.0.0.1"), 0}) {
        accept();
        thread_ = std::thread([this] { io_.run(); });
    }
    ~MiniHttp() {
        io_.stop();
        thread_.join();
    }
    uint16_t port() const { return acceptor_.local_endpoint().port(); }
    std::vector<std::string> targets() {
        std::lock_guard<std::mutex> lock(mutex_);
        return targets_;
    }

private:
    void accept() {
        acceptor_.async_accept([this](boost::system::error_code ec, tcp::socket s) {
            if (ec) return;
            serve(s);
            accept();
        });
    }
    void serve(tcp::socket& s) {  // one small request, answered synchronously
        boost::beast::flat_buffer buf;
        http::request<http::string_body> req;
        boost::system::error_code ec;
        http::read(s, buf, req, ec);
        if (ec) return;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            targets_.push_back(std::string(req.method_string()) + " " + std::string(req.target()));
        }
        http::response<http::string_body> res{status_, req.version()};
        res.set(http::field::content_type, "application/json");
        res.body() = body_;
        res.prepare_payload();
        http::write(s, res, ec);
        s.shutdown(tcp::socket::shutdown_both, ec);
    }

    http::status status_;
    std::string body_;
    asio::io_context io_;
    tcp::acceptor acceptor_;
    std::thread thread_;
    std::mutex mutex_;
    std::vector<std::string> targets_;
};

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// A nested-format metadata file as FW 3.0 sensors serve it from /api/v1/sensor/metadata.
std::string sensor_json() {
    return slurp((pt_test::samples_dir() / "metadata" / "3_0_1_os-122246000293-128.json").string());
}

std::vector<std::string> daemon_args(const std::string& host, const std::string& metadata) {
    return pt_test::loopback_daemon_args(
        metadata, {"--set", "sensor.host=" + host, "--set", "sensor.http_timeout_s=3"});
}

// The daemon's log line carrying the fatal error (spdlog "critical").
std::string critical_line(const std::string& log) {
    std::istringstream in(log);
    for (std::string line; std::getline(in, line);)
        if (line.find("[critical]") != std::string::npos) return line;
    return "";
}

}  // namespace

TEST_CASE("persontrackd sensor.host: metadata fetched over HTTP describes the stream",
          "[daemon][http]") {
    // Proves the daemon asks GET /api/v1/sensor/metadata, uses the sensor's answer (no file
    // needed) and tells clients which sensor it is in VERSION.
    PT_REQUIRE_SAMPLES();
    MiniHttp server(http::status::ok, sensor_json());
    const std::string host = "127.0.0.1:" + std::to_string(server.port());
    const auto dir = pt_test::scratch_dir("http-ok");
    pt_test::Child d(daemon_args(host, "/nonexistent/sensor.json"), (dir / "d.log").string());
    const int tcp = d.wait_log_int(R"(track stream on tcp \S+ \(port (\d+)\))", 10);
    REQUIRE(tcp > 0);
    pt_test::LineClient client(static_cast<uint16_t>(tcp));
    std::string line;
    REQUIRE(client.read_line(line));
    const auto version = nlohmann::json::parse(line);
    CHECK(version["class"] == "VERSION");
    CHECK(version["sensor_sn"].dump().find("122246000293") != std::string::npos);
    CHECK(version["lidar_mode"] == "1024x10");
    CHECK(server.targets() == std::vector<std::string>{"GET /api/v1/sensor/metadata"});
    CHECK(d.log().find("metadata from http://" + host + "/api/v1/sensor/metadata") !=
          std::string::npos);
    d.signal(SIGTERM);
    CHECK(d.wait(5) == 0);
}

TEST_CASE("persontrackd sensor.host: 404, garbage, unreachable give one error line and exit code",
          "[daemon][http]") {
    // Proves a sensor that cannot be asked (HTTP error, nothing listening) ends the daemon with
    // EX_IOERR and a sensor that answers nonsense with EX_DATAERR, each with one log line that
    // names the URL and the reason (the error body's own message too).
    const auto dir = pt_test::scratch_dir("http-bad");
    const std::string log = (dir / "d.log").string();
    SECTION("404") {
        MiniHttp server(http::status::not_found, "{\"error\":\"no such thing\"}");
        const std::string host = "127.0.0.1:" + std::to_string(server.port());
        pt_test::Child d(daemon_args(host, "/nonexistent/sensor.json"), log);
        CHECK(d.wait(10) == persontrack::kExitIoErr);
        CHECK(critical_line(d.log()) ==
              "persontrackd: [critical] metadata: http://" + host +
                  "/api/v1/sensor/metadata: HTTP 404 Not Found: no such thing (and no file "
                  "/nonexistent/sensor.json)");
    }
    SECTION("garbage") {
        MiniHttp server(http::status::ok, "<html>this is not a sensor</html>");
        const std::string host = "127.0.0.1:" + std::to_string(server.port());
        pt_test::Child d(daemon_args(host, "/nonexistent/sensor.json"), log);
        CHECK(d.wait(10) == persontrack::kExitDataErr);
        const std::string err = critical_line(d.log());
        INFO(err);
        CHECK(err.rfind(
                  "persontrackd: [critical] metadata: http://" + host + "/api/v1/sensor/metadata: ",
                  0) == 0);
        CHECK(err.find("(and no file /nonexistent/sensor.json)") != std::string::npos);
    }
    SECTION("unreachable") {
        uint16_t closed = 0;
        {  // a port nobody listens on any more
            asio::io_context io;
            tcp::acceptor a(io, {asio::ip::make_address("127.0.0.1"), 0});
            closed = a.local_endpoint().port();
        }
        const std::string host = "127.0.0.1:" + std::to_string(closed);
        pt_test::Child d(daemon_args(host, "/nonexistent/sensor.json"), log);
        CHECK(d.wait(10) == persontrack::kExitIoErr);
        const std::string err = critical_line(d.log());
        INFO(err);
        CHECK(err.rfind(
                  "persontrackd: [critical] metadata: http://" + host + "/api/v1/sensor/metadata: ",
                  0) == 0);
        CHECK(err.find("refused") != std::string::npos);
    }
}

TEST_CASE("persontrackd sensor.host: on a 404 the metadata file is used", "[daemon][http]") {
    // Proves the file is the fallback: the daemon starts on it and its log says why.
    // Its own test case, so that without the real samples only this one is reported skipped.
    PT_REQUIRE_SAMPLES();
    const auto dir = pt_test::scratch_dir("http-fallback");
    MiniHttp server(http::status::not_found, "");
    const std::string host = "127.0.0.1:" + std::to_string(server.port());
    const std::string file = (pt_test::samples_dir() / "OS-1-32-G_v2.1.1_1024x10.json").string();
    pt_test::Child d(daemon_args(host, file), (dir / "d.log").string());
    const int tcp = d.wait_log_int(R"(track stream on tcp \S+ \(port (\d+)\))", 10);
    CHECK(tcp > 0);
    CHECK(d.log().find("metadata from " + file + " (sensor: http://" + host +
                       "/api/v1/sensor/metadata: HTTP 404 Not Found)") != std::string::npos);
    d.signal(SIGTERM);
    CHECK(d.wait(5) == 0);
}
