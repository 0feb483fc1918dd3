// The sensor's HTTP API (FW 2.x and 3.x): one request at a time with a deadline (Boost.Beast),
// and the configuration endpoint /api/v1/sensor/config that ouster-ros and ouster-cli use.
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "persontrack/exit_codes.h"

namespace persontrack::daemon {

// exit_code: kExitIoErr when the sensor could not be asked or refused (unreachable, timeout,
// HTTP status), kExitDataErr when its answer is not what the API returns.
struct SensorHttpError : std::runtime_error {
    explicit SensorHttpError(const std::string& what, int code = kExitIoErr)
        : std::runtime_error(what), exit_code(code) {}
    int exit_code;
};

// "HOST", "HOST:PORT" or "[V6]:PORT" (port 80 when not given).
struct SensorAddress {
    std::string host;
    int port = 80;
    std::string url(const std::string& target) const;  // "http://HOST[:PORT]TARGET"
};
SensorAddress parse_sensor_address(const std::string& text);

struct HttpReply {
    int status = 0;
    std::string reason;
    std::string body;
};

// One request (method "GET", or "POST" of a JSON body); throws SensorHttpError "URL: reason"
// when no answer came within timeout_s. Any HTTP status is returned, not thrown.
HttpReply http_request(const SensorAddress& sensor, const std::string& method,
                       const std::string& target, const std::string& body, double timeout_s);

// The sensor's own words in an error body ({"error": {"description": ...}}, {"error": "..."},
// {"message": "..."}, else the text itself), one line of at most 200 characters.
std::string reply_message(const std::string& body);

// GET or POST that must answer 2xx: returns the body; else throws SensorHttpError
// "URL: HTTP 400 Bad Request: message".
std::string http_get(const SensorAddress& sensor, const std::string& target, double timeout_s);
std::string http_post(const SensorAddress& sensor, const std::string& target,
                      const std::string& json_body, double timeout_s);

// GET /api/v1/sensor/config: the active configuration (throws kExitDataErr unless an object).
nlohmann::json get_sensor_config(const SensorAddress& sensor, double timeout_s);

// The keys of wanted whose value the sensor's config lacks or holds differently
// (7502 and "7502" are the same value: FW versions differ in how they type numbers).
nlohmann::json changed_keys(const nlohmann::json& current, const nlohmann::json& wanted);

// "lidar_mode '512x10' -> '1024x10', udp_dest '' -> '10.0.0.2'" for the log.
std::string describe_changes(const nlohmann::json& current, const nlohmann::json& changes);

// POST /api/v1/sensor/config?reinit=true&persist=...: sets the keys and reinitialises.
void post_sensor_config(const SensorAddress& sensor, const nlohmann::json& changes, bool persist,
                        double timeout_s);

// Polls /api/v1/sensor/metadata/sensor_info until its status is RUNNING (INITIALIZING and no
// answer while it restarts are waited out); throws after wait_s, or at once on another status.
// Returns the seconds it took.
double wait_until_running(const SensorAddress& sensor, double wait_s, double timeout_s);

// This host's address on the route to the sensor (a connected UDP socket's local address; no
// packet is sent): the udp_dest the sensor must send to.
std::string local_address_towards(const SensorAddress& sensor);

}  // namespace persontrack::daemon
