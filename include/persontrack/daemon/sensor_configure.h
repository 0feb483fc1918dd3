// sensor.configure: at start the daemon makes the sensor send what the config expects, where it
// listens (udp_dest, ports, lidar_mode, timestamp_mode, lidar profile), before its metadata.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "persontrack/daemon/config.h"
#include "persontrack/daemon/sensor_http.h"

namespace persontrack::daemon {

// The keys sensor.* asks of a sensor whose config is `current`: udp_dest (auto: this host's
// address towards the sensor, or the multicast group), both ports, operating_mode NORMAL, and
// the modes the config names. FW 2.0/2.1 call udp_dest udp_ip and have no profile (LEGACY).
nlohmann::json wanted_sensor_config(const SensorConfig& sensor, const SensorAddress& address,
                                    const nlohmann::json& current);

// GET the config, POST only the keys that differ, wait until the sensor runs again; logs what
// changed in one line. Throws SensorHttpError naming the sensor's reply.
void configure_sensor(const SensorConfig& sensor);

}  // namespace persontrack::daemon
