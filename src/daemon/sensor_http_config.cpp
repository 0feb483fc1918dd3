// The sensor's configuration endpoint: read it, post the keys that differ, wait for the restart.
#include <algorithm>
#include <boost/asio/ip/udp.hpp>
#include <chrono>
#include <cstdio>
#include <thread>

#include "persontrack/daemon/sensor_http.h"

namespace persontrack::daemon {
namespace {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr const char* kConfigTarget = "/api/v1/sensor/config";
constexpr const char* kSensorInfoTarget = "/api/v1/sensor/metadata/sensor_info";

bool same_value(const json& a, const json& b) {
    if (a.is_number() && b.is_number()) return a.get<double>() == b.get<double>();
    const auto text = [](const json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); };
    return text(a) == text(b);
}

double since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

// One poll of sensor_info: its status, or "" with why in `last` when there was no usable answer.
std::string poll_status(const SensorAddress& a, double timeout_s, std::string& last) {
    HttpReply r;
    try {
        r = http_request(a, "GET", kSensorInfoTarget, "", timeout_s);
    } catch (const SensorHttpError& e) {  // the sensor's web server restarts with it
        last = e.what();
        return "";
    }
    if (r.status != 200) {
        last = "HTTP " + std::to_string(r.status) + " " + r.reason;
        return "";
    }
    const auto j = json::parse(r.body, nullptr, false);
    if (!j.is_object() || !j.contains("status") || !j["status"].is_string())
        throw SensorHttpError(a.url(kSensorInfoTarget) +
                                  ": not sensor_info (no \"status\"): " + reply_message(r.body),
                              kExitDataErr);
    return j["status"].get<std::string>();
}

}  // namespace

json get_sensor_config(const SensorAddress& a, double timeout_s) {
    const std::string body = http_get(a, kConfigTarget, timeout_s);
    const auto j = json::parse(body, nullptr, false);
    if (!j.is_object())
        throw SensorHttpError(a.url(kConfigTarget) + ": not a sensor config (expected a JSON " +
                                  "object): " + reply_message(body),
                              kExitDataErr);
    return j;
}

json changed_keys(const json& current, const json& wanted) {
    json out = json::object();
    for (const auto& [key, value] : wanted.items()) {
        const auto it = current.find(key);
        if (it == current.end() || !same_value(*it, value)) out[key] = value;
    }
    return out;
}

std::string describe_changes(const json& current, const json& changes) {
    const auto shown = [](const json& v) {
        return v.is_string() ? "'" + v.get<std::string>() + "'" : v.dump();
    };
    std::string out;
    for (const auto& [key, value] : changes.items()) {
        const auto it = current.find(key);
        out += (out.empty() ? "" : ", ") + key + " " +
               (it == current.end() ? "(unset)" : shown(*it)) + " -> " + shown(value);
    }
    return out;
}

void post_sensor_config(const SensorAddress& a, const json& changes, bool persist,
                        double timeout_s) {
    const std::string target =
        std::string(kConfigTarget) + "?reinit=true&persist=" + (persist ? "true" : "false");
    http_post(a, target, changes.dump(), timeout_s);
}

double wait_until_running(const SensorAddress& a, double wait_s, double timeout_s) {
    const auto t0 = Clock::now();
    std::string last = "no answer yet";
    for (;;) {
        const double left = wait_s - since(t0);
        const std::string status = poll_status(a, std::clamp(left, 0.1, timeout_s), last);
        if (status == "RUNNING") return since(t0);
        if (!status.empty() && status != "INITIALIZING")
            throw SensorHttpError(a.url(kSensorInfoTarget) + ": sensor status " + status +
                                  " after reinitialising (see " + a.url("/api/v1/sensor/alerts") +
                                  ")");
        if (!status.empty()) last = "status " + status;
        if (since(t0) >= wait_s) {
            char waited[32];
            std::snprintf(waited, sizeof waited, "%g", wait_s);
            throw SensorHttpError(a.url(kSensorInfoTarget) + ": not RUNNING within " + waited +
                                  " s of reinitialising (last: " + last + ")");
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
}

std::string local_address_towards(const SensorAddress& a) {
    namespace asio = boost::asio;
    boost::system::error_code ec;
    asio::io_context io;
    asio::ip::udp::resolver resolver(io);
    const auto endpoints = resolver.resolve(a.host, std::to_string(a.port), ec);
    if (!ec)
        for (const auto& e : endpoints) {
            asio::ip::udp::socket s(io);
            s.open(e.endpoint().protocol(), ec);
            if (!ec) s.connect(e.endpoint(), ec);  // picks the route; sends nothing
            if (ec) continue;
            auto local = s.local_endpoint(ec).address();
            if (ec) continue;
            if (local.is_v6()) {  // the sensor wants a plain address, no "%eth0" scope
                auto v6 = local.to_v6();
                v6.scope_id(0);
                return v6.to_string();
            }
            return local.to_string();
        }
    throw SensorHttpError("udp_dest auto: no route from this host to " + a.host + ": " +
                          ec.message());
}

}  // namespace persontrack::daemon
