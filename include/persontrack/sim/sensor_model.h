// Which sensor the simulator imitates: a metadata JSON (or the built-in OS1-32) set to a mode.
#pragma once

#include <string>

#include "persontrack/ouster/sensor_info.h"
#include "persontrack/sim/scenario.h"

namespace persontrack::sim {

// A real OS-1-32-G (FW 2.1.1) beam table, so the simulator works without ../shared.
const char* builtin_os1_32_metadata();

// Base metadata (builtin or file) switched to the spec's lidar_mode and profile; pixel shifts
// scale with the column count. Throws ScenarioError naming the field.
ouster::SensorInfo make_sensor_info(const SensorSpec& spec, const std::string& base_dir);

// Metadata JSON (legacy flat layout with data_format.udp_profile_lidar) that load_metadata reads
// back to the same SensorInfo.
std::string metadata_json(const ouster::SensorInfo& info);

}  // namespace persontrack::sim
