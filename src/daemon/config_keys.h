// Internal: the table of config keys, one typed, range-checked setter per key path.
#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <string>
#include <vector>

#include "persontrack/daemon/config.h"

namespace persontrack::daemon::detail {

// Where a value came from, so every error can say "FILE:LINE:COL: key.path: ...".
struct Place {
    std::string source;
    std::string key;
    YAML::Mark mark;
    std::string where() const;  // "FILE:LINE:COL" (1-based), or "FILE" without a mark
    [[noreturn]] void fail(const std::string& what) const;
};

using Setter = std::function<void(DaemonConfig&, const YAML::Node&, const Place&)>;

struct Key {
    std::string path;
    Setter set;
};

// Scalar readers: throw ConfigError through place.fail() on a wrong type or range.
std::string read_string(const YAML::Node& node, const Place& place);
bool read_bool(const YAML::Node& node, const Place& place);
long long read_int(const YAML::Node& node, const Place& place, long long lo, long long hi);
double read_double(const YAML::Node& node, const Place& place, double lo, double hi,
                   bool lo_open = false);
std::vector<std::string> read_string_list(const YAML::Node& node, const Place& place);

template <typename Get>
Setter int_key(Get get, long long lo, long long hi) {
    return [get, lo, hi](DaemonConfig& c, const YAML::Node& n, const Place& p) {
        get(c) = static_cast<std::decay_t<decltype(get(c))>>(read_int(n, p, lo, hi));
    };
}
template <typename Get>
Setter real_key(Get get, double lo, double hi, bool lo_open = false) {
    return [get, lo, hi, lo_open](DaemonConfig& c, const YAML::Node& n, const Place& p) {
        get(c) = static_cast<std::decay_t<decltype(get(c))>>(read_double(n, p, lo, hi, lo_open));
    };
}
template <typename Get>
Setter bool_key(Get get) {
    return
        [get](DaemonConfig& c, const YAML::Node& n, const Place& p) { get(c) = read_bool(n, p); };
}
template <typename Get>
Setter string_key(Get get) {
    return
        [get](DaemonConfig& c, const YAML::Node& n, const Place& p) { get(c) = read_string(n, p); };
}

// One of an option's names (its enum <-> name table), stored as the enum.
template <typename Get, typename E>
Setter enum_key(Get get, const perception::NameTable<E>& names) {
    return [get, &names](DaemonConfig& c, const YAML::Node& n, const Place& p) {
        const std::string v = read_string(n, p);
        if (const auto e = perception::from_string(names, v)) {
            get(c) = *e;
            return;
        }
        std::string all;
        for (const auto& [e, name] : names) all += (all.empty() ? "" : ", ") + std::string(name);
        p.fail("unknown value '" + v + "' (expected one of " + all + ")");
    };
}

// pipeline.* (config_pipeline_keys.cpp, from the settings table perception/settings.h) and
// everything else.
std::vector<Key> pipeline_keys();
std::vector<Key> daemon_keys();
std::vector<Key> sensor_configure_keys();  // config_sensor_configure_keys.cpp
std::vector<Key> mqtt_keys();              // config_mqtt_keys.cpp
std::vector<Key> zone_keys();              // config_zone_keys.cpp: site.*, zones.*

}  // namespace persontrack::daemon::detail
