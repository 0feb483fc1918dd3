// `persontrack sensor-config HOST [--set key=value ...]`: show the sensor's configuration and
// change keys by hand through its HTTP API (/api/v1/sensor/config, FW 2.x and 3.x).
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "persontrack/daemon/sensor_http.h"
#include "persontrack/exit_codes.h"

namespace persontrack::cli {
namespace {

using json = nlohmann::json;
namespace pd = persontrack::daemon;

struct SensorConfigOptions {
    std::string host;
    std::vector<std::string> sets;
    bool json_out = false, persist = false;
    double timeout_s = 5.0, reinit_timeout_s = 60.0;
};

// "7502" -> 7502, "true" -> true, "[0,360000]" -> array; anything else ("1024x10") a string.
json typed_value(const std::string& text) {
    const auto j = json::parse(text, nullptr, false);
    return j.is_discarded() || j.is_object() ? json(text) : j;
}

void print_config(const json& config, const std::string& url, bool as_json) {
    if (as_json) {
        std::cout << config.dump(4) << "\n";
        return;
    }
    std::printf("sensor config of %s\n", url.c_str());
    size_t width = 0;
    for (const auto& [key, value] : config.items()) width = std::max(width, key.size());
    for (const auto& [key, value] : config.items()) {
        const std::string shown = value.is_string() ? value.get<std::string>() : value.dump();
        std::printf("  %-*s  %s\n", int(width), key.c_str(), shown.c_str());
    }
}

// The keys asked for; "udp_dest=auto" is this host's address on the route to the sensor.
bool wanted_keys(const SensorConfigOptions& o, const pd::SensorAddress& a, json& wanted) {
    wanted = json::object();
    for (const auto& s : o.sets) {
        const auto eq = s.find('=');
        if (eq == std::string::npos || eq == 0) {
            std::cerr << "persontrack sensor-config: --set " << s
                      << ": expected key=value (e.g. lidar_mode=1024x10)\n";
            return false;
        }
        const std::string key = s.substr(0, eq), value = s.substr(eq + 1);
        const bool dest = key == "udp_dest" || key == "udp_ip";
        wanted[key] =
            dest && value == "auto" ? json(pd::local_address_towards(a)) : typed_value(value);
    }
    return true;
}

int run_sensor_config(const SensorConfigOptions& o) {
    const pd::SensorAddress a = pd::parse_sensor_address(o.host);
    const std::string url = a.url("/api/v1/sensor/config");
    // With --json, stdout carries only the config; what happens goes to stderr.
    std::ostream& say = o.json_out ? std::cerr : std::cout;
    try {
        json current = pd::get_sensor_config(a, o.timeout_s);
        json wanted;
        if (!wanted_keys(o, a, wanted)) return kExitUsage;
        const json changes = pd::changed_keys(current, wanted);
        if (!o.sets.empty() && changes.empty())
            say << "nothing to change: the sensor has those values\n";
        if (!changes.empty()) {
            say << "setting " << pd::describe_changes(current, changes)
                << (o.persist ? " (persisted)" : "") << "; the sensor reinitialises" << std::endl;
            pd::post_sensor_config(a, changes, o.persist, o.timeout_s);
            const double took = pd::wait_until_running(a, o.reinit_timeout_s, o.timeout_s);
            char line[64];
            std::snprintf(line, sizeof line, "sensor RUNNING again after %.1f s\n", took);
            say << line;
            current = pd::get_sensor_config(a, o.timeout_s);
        }
        print_config(current, url, o.json_out);
        return kExitOk;
    } catch (const pd::SensorHttpError& e) {
        std::cerr << "persontrack sensor-config: " << e.what() << "\n";
        return e.exit_code;
    }
}

}  // namespace

void add_sensor_config(CLI::App& app, int& exit_code) {
    auto c = std::make_shared<SensorConfigOptions>();
    auto* cmd = app.add_subcommand(
        "sensor-config",
        "Show a sensor's configuration, or change keys (--set) through its HTTP API");
    cmd->footer(
        "Only keys whose value differs are sent; the sensor then reinitialises and this waits "
        "until it runs again.\nExamples:\n"
        "  persontrack sensor-config os-122246000293.local\n"
        "  persontrack sensor-config 192.168.1.20 --set udp_dest=auto --set lidar_mode=1024x10\n"
        "udp_dest=auto is this host's address on the route to the sensor. Without --persist "
        "the sensor forgets the change at its next power cycle.");
    cmd->add_option("host", c->host, "Sensor hostname or IP, optionally :PORT")->required();
    cmd->add_option("--set", c->sets, "Change one key: key=value (repeatable)");
    cmd->add_flag("--json", c->json_out, "Print the configuration as JSON");
    cmd->add_flag("--persist", c->persist, "Keep the change across the sensor's power cycles");
    cmd->add_option("--timeout", c->timeout_s, "Seconds to wait for each HTTP answer")
        ->capture_default_str()
        ->check(CLI::Range(0.1, 600.0));
    cmd->add_option("--reinit-timeout", c->reinit_timeout_s,
                    "Seconds to wait for the sensor to run again after a change")
        ->capture_default_str()
        ->check(CLI::Range(1.0, 600.0));
    cmd->callback([c, &exit_code] { exit_code = run_sensor_config(*c); });
}

}  // namespace persontrack::cli
