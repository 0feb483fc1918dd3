// Where the daemon's sensor description comes from: the sensor's HTTP API or a file.
#pragma once

#include <stdexcept>
#include <string>

#include "persontrack/daemon/config.h"
#include "persontrack/ouster/sensor_info.h"

namespace persontrack::daemon {

struct MetadataSourceError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// GET http://HOST[:PORT]/api/v1/sensor/metadata; throws MetadataSourceError "HOST: reason".
std::string fetch_sensor_metadata(const std::string& host, double timeout_s, int port = 80);

// Sensor host when set (falling back to the file if the request fails), else the file.
// from (out) says which was used, for the log. Throws MetadataSourceError naming the source.
ouster::SensorInfo obtain_metadata(const SensorConfig& sensor, std::string& from);

}  // namespace persontrack::daemon
