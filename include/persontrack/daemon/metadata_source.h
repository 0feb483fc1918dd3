// Where the daemon's sensor description comes from: the sensor's HTTP API or a file.
#pragma once

#include <stdexcept>
#include <string>

#include "persontrack/daemon/config.h"
#include "persontrack/exit_codes.h"
#include "persontrack/ouster/sensor_info.h"

namespace persontrack::daemon {

// exit_code: kExitIoErr when the sensor could not be asked (unreachable, timeout, HTTP status),
// kExitDataErr when what came back (or the file) is not usable metadata.
struct MetadataSourceError : std::runtime_error {
    explicit MetadataSourceError(const std::string& what, int code = kExitDataErr)
        : std::runtime_error(what), exit_code(code) {}
    int exit_code;
};

// GET http://HOST[:PORT]/api/v1/sensor/metadata; throws MetadataSourceError "URL: reason".
std::string fetch_sensor_metadata(const std::string& host, double timeout_s, int port = 80);

// Sensor host when set (falling back to the file if the request fails), else the file.
// from (out) says which was used, for the log. Throws MetadataSourceError naming the source.
ouster::SensorInfo obtain_metadata(const SensorConfig& sensor, std::string& from);

}  // namespace persontrack::daemon
