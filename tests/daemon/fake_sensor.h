// Test helper: an Ouster sensor's HTTP API on loopback, as FW 2.x and 3.x answer it, built from
// a real sensor's metadata file (its config_params is the sensor's config). It serves
// GET/POST /api/v1/sensor/config, /api/v1/sensor/metadata[/sensor_info], refuses values the
// sensor would refuse, reinitialises (INITIALIZING for a few polls, new initialization_id),
// records every request, and can accept connections without ever answering.
#pragma once

#include <algorithm>
#include <atomic>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

namespace pt_test {

enum class Firmware { V2, V3 };

struct HttpRecord {
    std::string method, target, body;
};

class FakeSensor {
public:
    using json = nlohmann::json;

    FakeSensor(json metadata, Firmware fw)
        : metadata_(std::move(metadata)),
          fw_(fw),
          acceptor_(io_, {boost::asio::ip::make_address("127.0.0.1"), 0}) {
        config_ = metadata_.at("config_params");
        accept();
        thread_ = std::thread([this] { io_.run(); });
    }
    ~FakeSensor() {
        io_.stop();
        thread_.join();
    }
    FakeSensor(const FakeSensor&) = delete;
    FakeSensor& operator=(const FakeSensor&) = delete;

    uint16_t port() const { return acceptor_.local_endpoint().port(); }
    std::string host() const { return "127.0.0.1:" + std::to_string(port()); }

    // Knobs, set before the client runs.
    std::atomic<bool> silent{false};          // accept, read nothing, never answer
    std::atomic<bool> garbage_config{false};  // GET /api/v1/sensor/config answers an HTML page
    std::atomic<int> initializing_polls{2};   // sensor_info: INITIALIZING this often after a POST
    void set(const std::string& key, json value) {
        std::lock_guard<std::mutex> lock(mutex_);
        config_[key] = std::move(value);
    }

    json config() {
        std::lock_guard<std::mutex> lock(mutex_);
        return config_;
    }
    std::vector<HttpRecord> requests() {
        std::lock_guard<std::mutex> lock(mutex_);
        return requests_;
    }
    std::vector<std::string> targets() {
        std::vector<std::string> out;
        for (const auto& r : requests()) out.push_back(r.method + " " + r.target);
        return out;
    }
    // Bodies of the POSTs to /api/v1/sensor/config, parsed.
    std::vector<json> posted() {
        std::vector<json> out;
        for (const auto& r : requests())
            if (r.method == "POST") out.push_back(json::parse(r.body, nullptr, false));
        return out;
    }

private:
    using tcp = boost::asio::ip::tcp;
    using Request = boost::beast::http::request<boost::beast::http::string_body>;
    using Response = boost::beast::http::response<boost::beast::http::string_body>;
    using status = boost::beast::http::status;

    void accept() {
        acceptor_.async_accept([this](boost::system::error_code ec, tcp::socket s) {
            if (ec) return;
            if (silent)
                held_.push_back(std::move(s));  // open, unanswered: the client's deadline ends it
            else
                serve(s);
            accept();
        });
    }

    void serve(tcp::socket& s) {  // one small request, answered synchronously
        boost::beast::flat_buffer buf;
        Request req;
        boost::system::error_code ec;
        boost::beast::http::read(s, buf, req, ec);
        if (ec) return;
        Response res;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            requests_.push_back(
                {std::string(req.method_string()), std::string(req.target()), req.body()});
            res = answer(req);
        }
        res.version(req.version());
        res.prepare_payload();
        boost::beast::http::write(s, res, ec);
        s.shutdown(tcp::socket::shutdown_both, ec);
    }

    static Response reply(status st, const std::string& body) {
        Response r{st, 11};
        r.set(boost::beast::http::field::content_type, "application/json");
        r.body() = body;
        return r;
    }

    // A refusal as the firmware words it: FW 2.x wraps its TCP command's failure in a 500
    // (ouster-sdk issue 437 shows that body); FW 3.x is taken to answer 400 in the same envelope.
    Response refuse(const std::string& key, const json& value) const {
        const std::string v = value.is_string() ? value.get<std::string>() : value.dump();
        if (fw_ == Firmware::V2)
            return reply(status::internal_server_error,
                         json{{"error",
                               {{"title", "500 Internal Server Error"},
                                {"description", "Command \"set_config_param " + key + " " + v +
                                                    "\" failed: error: Invalid configuration "
                                                    "value"}}}}
                             .dump());
        return reply(status::bad_request,
                     json{{"error",
                           {{"title", "400 Bad Request"},
                            {"description", "Invalid value '" + v + "' for " + key}}}}
                         .dump());
    }

    bool valid(const std::string& key, const json& value) const {
        static const std::vector<std::string> modes = {"512x10", "512x20", "1024x10", "1024x20",
                                                       "2048x10"};  // this model has no 4096x5
        if (!config_.contains(key)) return false;                   // unknown parameter
        if (key == "lidar_mode")
            return value.is_string() &&
                   std::find(modes.begin(), modes.end(), value.get<std::string>()) != modes.end();
        if (key == "udp_port_lidar" || key == "udp_port_imu")
            return value.is_number_integer() && value.get<int>() >= 0 && value.get<int>() <= 65535;
        return true;
    }

    Response post_config(const Request& req) {
        const auto body = json::parse(req.body(), nullptr, false);
        if (!body.is_object()) return refuse(".", req.body());
        for (const auto& [k, v] : body.items())
            if (!valid(k, v)) return refuse(k, v);  // nothing applied, as the sensor does
        for (const auto& [k, v] : body.items()) config_[k] = v;
        if (req.target().find("reinit=false") == std::string::npos) {
            pending_ = initializing_polls;
            auto& id = metadata_["sensor_info"]["initialization_id"];
            id = id.is_number() ? id.get<int>() + 1 : 1;
        }
        return reply(status::no_content, "");
    }

    // The metadata a sensor in the current config serves: its data format follows lidar_mode.
    json current_metadata() const {
        json m = metadata_;
        m["config_params"] = config_;
        const std::string mode = config_.value("lidar_mode", "1024x10");
        const int w = std::stoi(mode.substr(0, mode.find('x')));
        auto& f = m["lidar_data_format"];
        const int old_w = f.value("columns_per_frame", 1024);
        f["columns_per_frame"] = w;
        f["column_window"] = {0, w - 1};
        f["fps"] = std::stoi(mode.substr(mode.find('x') + 1));
        for (auto& shift : f["pixel_shift_by_row"]) shift = shift.get<int>() * w / old_w;
        if (config_.contains("udp_profile_lidar"))
            f["udp_profile_lidar"] = config_["udp_profile_lidar"];
        return m;
    }

    Response answer(const Request& req) {
        const std::string t(req.target());
        const bool get = req.method() == boost::beast::http::verb::get;
        if (t.rfind("/api/v1/sensor/config", 0) == 0 && !get) return post_config(req);
        if (t == "/api/v1/sensor/config")
            return garbage_config ? reply(status::ok, "<html><body>Ouster</body></html>")
                                  : reply(status::ok, config_.dump());
        if (t == "/api/v1/sensor/metadata/sensor_info") {
            json info = metadata_["sensor_info"];
            info["status"] = pending_ > 0 ? "INITIALIZING" : "RUNNING";
            if (pending_ > 0) --pending_;
            return reply(status::ok, info.dump());
        }
        if (t == "/api/v1/sensor/metadata") return reply(status::ok, current_metadata().dump());
        return reply(status::not_found, json{{"error", "no such endpoint: " + t}}.dump());
    }

    json metadata_, config_;
    Firmware fw_;
    int pending_ = 0;
    boost::asio::io_context io_;
    tcp::acceptor acceptor_;
    std::vector<tcp::socket> held_;
    std::thread thread_;
    std::mutex mutex_;
    std::vector<HttpRecord> requests_;
};

}  // namespace pt_test
