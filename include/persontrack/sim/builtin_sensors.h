// The sensors `sensor.metadata: builtin:MODEL` names: real beam tables compiled in, so the
// simulator and the scene generator need no metadata file (issue 14).
#pragma once

#include <string>
#include <vector>

namespace persontrack::sim {

struct BuiltinSensor {
    const char* model;          // "OS-0-32", as in `builtin:OS-0-32`
    int channels;               // beams
    const char* metadata_json;  // a metadata file's text (legacy layout, 1024x10)
};

const std::vector<BuiltinSensor>& builtin_sensors();
// The metadata JSON of a model ("OS-2-128"), or nullptr when there is no such built-in.
const char* builtin_sensor_metadata(const std::string& model);
// "builtin:OS-0-32, builtin:OS-0-128, ...", for error messages.
std::string builtin_sensor_names();

}  // namespace persontrack::sim
