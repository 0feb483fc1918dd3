// Parse Ouster sensor metadata JSON: legacy flat (FW <= 2.x) and nested (FW >= 2.4) layouts.
#pragma once

#include <stdexcept>
#include <string>

#include "persontrack/ouster/sensor_info.h"

namespace persontrack::ouster {

// Thrown for metadata that cannot describe a sensor; what() is one line naming the field.
struct MetadataError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Missing optional fields get the SDK's defaults (by product line where the SDK does so).
SensorInfo parse_metadata(const std::string& json_text);
SensorInfo load_metadata(const std::string& path);  // errors are prefixed with the path

}  // namespace persontrack::ouster
