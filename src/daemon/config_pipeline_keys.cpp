// pipeline.* keys: one per row of the settings table (perception/settings.h), with its range,
// plus the preset.
#include <type_traits>

#include "config_keys.h"
#include "persontrack/perception/settings.h"

namespace persontrack::daemon::detail {

namespace {

using perception::PipelineParams;
using perception::Setting;

// A typed, range-checked setter for the row's field.
Setter setter_for(const Setting& s) {
    return std::visit(
        [&](auto field) -> Setter {
            auto get = [field](DaemonConfig & c) -> auto& { return field(c.pipeline); };
            using T = std::decay_t<decltype(field(std::declval<PipelineParams&>()))>;
            if constexpr (std::is_same_v<T, float>)
                return real_key(get, s.lo, s.hi, s.lo_open);
            else if constexpr (std::is_same_v<T, int>)
                return int_key(get, static_cast<long long>(s.lo), static_cast<long long>(s.hi));
            else if constexpr (std::is_same_v<T, bool>)
                return bool_key(get);
            else
                return enum_key(get, names_of(T{}));
        },
        s.field);
}

}  // namespace

std::vector<Key> pipeline_keys() {
    std::vector<Key> keys = {
        // preset is applied before every other pipeline key (see config.cpp), so only checked here.
        {"pipeline.preset",
         [](DaemonConfig& c, const YAML::Node& n, const Place& p) {
             const std::string name = read_string(n, p);
             if (name != "default" && name != "paper")
                 p.fail("unknown preset '" + name + "' (expected default or paper)");
             c.pipeline.preset = name;
         }},
    };
    for (const Setting& s : perception::pipeline_settings()) {
        Setter set = setter_for(s);
        if (std::string(s.key) == "frame_period_s")  // given, it overrides the sensor's mode
            set = [set](DaemonConfig& c, const YAML::Node& n, const Place& p) {
                set(c, n, p);
                c.frame_period_set = true;
            };
        keys.push_back({std::string("pipeline.") + s.key, std::move(set)});
    }
    return keys;
}

}  // namespace persontrack::daemon::detail
