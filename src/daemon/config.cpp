// Config loading: walk the YAML tree, look every key path up in the key table, report the first
// problem as "FILE:LINE:COL: key.path: what is wrong".
#include "persontrack/daemon/config.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "config_keys.h"
#include "persontrack/yaml_read.h"

namespace persontrack::daemon {
namespace detail {

std::string Place::where() const {
    if (source.rfind("--set ", 0) == 0) return source;  // overrides: no file
    return yaml::position(source, mark);
}

void Place::fail(const std::string& what) const {
    throw ConfigError(where() + ": " + key + ": " + what);
}

using yaml::shown;

std::string read_string(const YAML::Node& n, const Place& p) {
    if (n.IsNull()) return "";
    if (!n.IsScalar()) p.fail("expected a string, got " + shown(n));
    return n.Scalar();
}

bool read_bool(const YAML::Node& n, const Place& p) {
    bool v = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v))
        p.fail("expected true or false, got " + shown(n));
    return v;
}

long long read_int(const YAML::Node& n, const Place& p, long long lo, long long hi) {
    long long v = 0;
    if (!n.IsScalar() || !YAML::convert<long long>::decode(n, v))
        p.fail("expected an integer, got " + shown(n));
    if (v < lo || v > hi)
        p.fail("must be between " + std::to_string(lo) + " and " + std::to_string(hi) + ", got " +
               n.Scalar());
    return v;
}

double read_double(const YAML::Node& n, const Place& p, double lo, double hi, bool lo_open) {
    const std::optional<double> number = yaml::finite_number(n);
    if (!number) p.fail("expected a number, got " + shown(n));
    const double v = *number;
    std::ostringstream range;
    range << (lo_open ? "greater than " : "at least ") << lo << " and at most " << hi;
    if ((lo_open ? v <= lo : v < lo) || v > hi)
        p.fail("must be " + range.str() + ", got " + n.Scalar());
    return v;
}

std::vector<std::string> read_string_list(const YAML::Node& n, const Place& p) {
    std::vector<std::string> out;
    if (n.IsNull()) return out;
    if (!n.IsSequence()) p.fail("expected a list, got " + shown(n));
    for (const auto& item : n) {
        Place ip = p;
        ip.mark = item.Mark();
        if (!item.IsScalar()) ip.fail("expected a list of strings, got " + shown(item));
        out.push_back(item.Scalar());
    }
    return out;
}

}  // namespace detail

namespace {

using detail::Key;
using detail::Place;

struct Schema {
    std::map<std::string, detail::Setter> leaves;
    std::map<std::string, bool> sections;  // every proper prefix of a leaf

    Schema() {
        for (auto keys : {detail::daemon_keys(), detail::sensor_configure_keys(),
                          detail::pipeline_keys(), detail::mqtt_keys(), detail::zone_keys()})
            for (auto& k : keys) {
                for (size_t dot = k.path.find('.'); dot != std::string::npos;
                     dot = k.path.find('.', dot + 1))
                    sections[k.path.substr(0, dot)] = true;
                leaves[k.path] = std::move(k.set);
            }
    }
};

const Schema& schema() {
    static const Schema s;
    return s;
}

void apply(DaemonConfig& c, const std::string& path, const YAML::Node& value,
           const std::string& source, const YAML::Mark& key_mark) {
    const Schema& s = schema();
    Place place{source, path, value.Mark().line >= 0 ? value.Mark() : key_mark};
    if (auto it = s.leaves.find(path); it != s.leaves.end()) {
        it->second(c, value, place);
        c.given[path] = YAML::Dump(value);
        c.where[path] = place.where();
        return;
    }
    if (!s.sections.count(path)) {
        place.mark = key_mark;
        place.fail("unknown key");
    }
    if (value.IsNull()) return;  // "output:" with nothing under it keeps the defaults
    if (!value.IsMap())
        place.fail("expected a mapping of keys, got " +
                   (value.IsScalar() ? "'" + value.Scalar() + "'" : std::string("a list")));
    for (const auto& kv : value) {
        Place kp{source, path, kv.first.Mark()};
        if (!kv.first.IsScalar()) kp.fail("keys must be plain names");
        apply(c, path + "." + kv.first.Scalar(), kv.second, source, kv.first.Mark());
    }
}

YAML::Node load_yaml(const std::string& text, const std::string& source, const std::string& key) {
    try {
        return YAML::Load(text);
    } catch (const YAML::ParserException& e) {
        Place p{source, key, e.mark};
        p.fail("invalid YAML: " + e.msg);
    }
}

// The preset picks the base values, so it is found (file, then --set) before any other key.
std::string find_preset(const YAML::Node& root, const std::vector<Override>& overrides) {
    std::string name = "default";
    if (root.IsMap()) {
        const YAML::Node pipeline = root["pipeline"];
        if (pipeline.IsDefined() && pipeline.IsMap()) {
            const YAML::Node preset = pipeline["preset"];
            if (preset.IsDefined() && preset.IsScalar()) name = preset.Scalar();
        }
    }
    for (const auto& o : overrides)
        if (o.key == "pipeline.preset") name = o.value;
    return name == "paper" ? "paper" : "default";  // bad names are reported by the key itself
}

}  // namespace

Override parse_override(const std::string& text) {
    const auto eq = text.find('=');
    // The key is echoed in messages, which must stay one line: only key.path characters.
    const bool plain_key = eq != std::string::npos && eq > 0 &&
                           std::all_of(text.begin(), text.begin() + long(eq), [](char ch) {
                               return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' ||
                                      ch == '.' || ch == '-';
                           });
    if (!plain_key)
        throw ConfigError(
            "--set: expected key.path=value with a key of letters, digits, '_', "
            "'.', '-'");
    if (text.find_first_of("\r\n", eq) != std::string::npos)
        throw ConfigError("--set " + text.substr(0, eq) + ": the value must be one line");
    return {text.substr(0, eq), text.substr(eq + 1)};
}

DaemonConfig parse_config(const std::string& yaml_text, const std::string& source_name,
                          const std::vector<Override>& overrides) {
    DaemonConfig c;
    c.source = source_name;
    const YAML::Node root = load_yaml(yaml_text, source_name, "(file)");
    c.pipeline = perception::preset_params(find_preset(root, overrides));
    if (!root.IsNull()) {
        if (!root.IsMap())
            Place{source_name, "(top level)", root.Mark()}.fail("expected a mapping of sections");
        for (const auto& kv : root) {
            Place kp{source_name, "(top level)", kv.first.Mark()};
            if (!kv.first.IsScalar()) kp.fail("keys must be plain names");
            apply(c, kv.first.Scalar(), kv.second, source_name, kv.first.Mark());
        }
    }
    for (const auto& o : overrides) {
        const std::string src = "--set " + o.key + "=" + o.value;
        YAML::Node value = load_yaml(o.value, src, o.key);
        apply(c, o.key, value, src, YAML::Mark::null_mark());
    }
    if (c.metadata_where.empty()) c.metadata_where = c.source;
    return c;
}

DaemonConfig load_config(const std::string& path, const std::vector<Override>& overrides) {
    if (path.empty()) return parse_config("", "<defaults>", overrides);
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw ConfigError(path + ": is a directory, not a config file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ConfigError(path + ": cannot read config file");
    std::ostringstream text;
    text << in.rdbuf();
    return parse_config(text.str(), path, overrides);
}

std::vector<std::string> restart_keys_changed(const DaemonConfig& running,
                                              const DaemonConfig& fresh) {
    const auto restart_only = [](const std::string& key) {
        return key.rfind("sensor.", 0) == 0 || key.rfind("site.", 0) == 0 ||
               key == "output.tcp.listen" || key.rfind("output.http.", 0) == 0 ||
               key == "output.tcp.send_buffer_bytes";
    };
    // A key unset on one side has its default there: compare what each side says, or "".
    const auto said = [](const DaemonConfig& c, const std::string& key) {
        const auto it = c.given.find(key);
        return it == c.given.end() ? std::string() : it->second;
    };
    std::vector<std::string> changed;
    for (const auto* side : {&running, &fresh})
        for (const auto& [key, value] : side->given)
            if (restart_only(key) && said(running, key) != said(fresh, key) &&
                std::find(changed.begin(), changed.end(), key) == changed.end())
                changed.push_back(key);
    std::sort(changed.begin(), changed.end());
    return changed;
}

void check_environment(const DaemonConfig& c) {
    if (c.sensor.configure && c.sensor.host.empty())
        throw ConfigError(c.source + ": sensor.configure: needs sensor.host, the sensor to set up");
    if (c.sensor.configure && (c.sensor.lidar_port == 0 || c.sensor.imu_port == 0))
        throw ConfigError(c.source +
                          ": sensor.configure: needs fixed sensor.lidar_port and sensor.imu_port "
                          "(0 picks a port the sensor cannot be told)");
    if (!c.sensor.host.empty()) return;  // fetched from the sensor at start
    std::error_code ec;
    if (!std::filesystem::is_regular_file(c.sensor.metadata, ec))
        throw ConfigError(c.metadata_where + ": sensor.metadata: file '" + c.sensor.metadata +
                          "' not found (set sensor.host to fetch it from the sensor)");
}

namespace {

// "" when `path` can be opened for reading as a regular file, else why not. O_NONBLOCK: a FIFO
// given by mistake is refused instead of waited on.
std::string unreadable(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) return std::strerror(errno);
    struct stat st {};
    const bool regular = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
    const bool dir = S_ISDIR(st.st_mode);
    ::close(fd);
    if (regular) return "";
    return dir ? "is a directory" : "not a regular file";
}

}  // namespace

void check_mqtt_files(const DaemonConfig& c) {
    const MqttConfig& m = c.output.mqtt;
    if (m.url.empty()) return;
    const std::pair<const char*, const std::string*> files[] = {
        {"output.mqtt.ca_file", &m.ca_file},
        {"output.mqtt.cert_file", &m.cert_file},
        {"output.mqtt.key_file", &m.key_file},
        {"output.mqtt.password_file", &m.password_file}};
    for (const auto& [key, file] : files) {
        if (file->empty()) continue;
        const std::string why = unreadable(*file);
        if (why.empty()) continue;
        const auto it = c.where.find(key);
        throw ConfigError((it == c.where.end() ? c.source : it->second) + ": " + key +
                          ": cannot read '" + *file + "': " + why);
    }
}

}  // namespace persontrack::daemon
