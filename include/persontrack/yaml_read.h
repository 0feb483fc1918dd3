// What the config, the zones file and the scenario parser share when they read YAML: where a
// node sits ("FILE:LINE:COL", one format in every file kind) and plain values, each parser
// raising its own error with it.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <initializer_list>
#include <optional>
#include <string>

namespace persontrack::yaml {

// "FILE:LINE:COL" (1-based), or FILE alone for a node without a position (e.g. --set values).
inline std::string position(const std::string& source, const YAML::Mark& m) {
    if (m.line < 0) return source;
    return source + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

// A node that is not what was expected, as a message shows it.
inline std::string shown(const YAML::Node& n) {
    if (n.IsScalar()) return "'" + n.Scalar() + "'";
    if (n.IsSequence()) return "a list";
    if (n.IsMap()) return "a mapping";
    return "nothing";
}

// A finite number, or nothing (not a scalar, not a number, inf or nan).
inline std::optional<double> finite_number(const YAML::Node& n) {
    double v = 0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v))
        return std::nullopt;
    return v;
}

// The first key of a mapping that is not one of `keys` (an undefined node when all are).
inline YAML::Node unknown_key(const YAML::Node& map, std::initializer_list<const char*> keys) {
    for (const auto& kv : map) {
        const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : "";
        bool known = false;
        for (const char* a : keys) known = known || k == a;
        if (!known) return kv.first;
    }
    return YAML::Node(YAML::NodeType::Undefined);
}

}  // namespace persontrack::yaml
