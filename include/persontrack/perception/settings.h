// The pipeline's settings, one row each: config key, field of PipelineParams, range, unit and
// meaning (settings.cpp). The config loader, the YAML reference, `persontrackd --settings` and
// preset comparisons all read this table; params.h holds the fields and their defaults.
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "persontrack/perception/params.h"

namespace persontrack::perception {

struct Setting {
    // Where the value lives; the alternative is the setting's type.
    using Field = std::variant<float& (*)(PipelineParams&), int& (*)(PipelineParams&),
                               bool& (*)(PipelineParams&), Prediction& (*)(PipelineParams&),
                               Assignment& (*)(PipelineParams&)>;
    const char* key;  // below `pipeline.`, e.g. "voxel.radius"
    Field field;
    double lo = 0, hi = 0;  // numbers: allowed range, hi included
    bool lo_open = false;   // lo itself not allowed
    const char* unit = "";
    const char* meaning = "";
};

// Every setting, in the order of the config reference (sections, then top-level keys).
const std::vector<Setting>& pipeline_settings();

// The value as the config writes it ("0.2", "3", "true", "kalman").
std::string setting_value(const Setting& s, const PipelineParams& p);
// Range as text ("0 < x <= 5", "0..1000000"), "true or false", or the choices ("shift, ...").
std::string setting_range(const Setting& s);
// Keys (as in the table) whose values differ between a and b.
std::vector<std::string> differing_settings(const PipelineParams& a, const PipelineParams& b);

}  // namespace persontrack::perception
