// sensor.configure at daemon start: what the config asks of the sensor, and setting it.
#include "persontrack/daemon/sensor_configure.h"

#include <spdlog/spdlog.h>

namespace persontrack::daemon {
using json = nlohmann::json;

json wanted_sensor_config(const SensorConfig& s, const SensorAddress& a, const json& current) {
    json w = json::object();
    std::string dest = s.udp_dest;
    if (dest == "auto")
        dest = s.multicast_group.empty() ? local_address_towards(a) : s.multicast_group;
    const bool old_name = !current.contains("udp_dest") && current.contains("udp_ip");
    w[old_name ? "udp_ip" : "udp_dest"] = dest;
    w["udp_port_lidar"] = s.lidar_port;
    w["udp_port_imu"] = s.imu_port;
    if (current.contains("operating_mode"))
        w["operating_mode"] = "NORMAL";  // STANDBY sends nothing
    if (!s.lidar_mode.empty()) w["lidar_mode"] = s.lidar_mode;
    if (!s.timestamp_mode.empty()) w["timestamp_mode"] = s.timestamp_mode;
    // Before FW 2.2 there is no profile key and every packet is LEGACY.
    if (!s.udp_profile_lidar.empty() &&
        (current.contains("udp_profile_lidar") || s.udp_profile_lidar != "LEGACY"))
        w["udp_profile_lidar"] = s.udp_profile_lidar;
    return w;
}

void configure_sensor(const SensorConfig& s) {
    const SensorAddress a = parse_sensor_address(s.host);
    const json current = get_sensor_config(a, s.http_timeout_s);
    const json wanted = wanted_sensor_config(s, a, current);
    const json changes = changed_keys(current, wanted);
    const std::string url = a.url("/api/v1/sensor/config");
    if (changes.empty()) {
        spdlog::info("sensor.configure: {} already has {}; nothing to change", url, wanted.dump());
        return;
    }
    spdlog::info("sensor.configure: {}: setting {}; the sensor reinitialises", url,
                 describe_changes(current, changes));
    post_sensor_config(a, changes, false, s.http_timeout_s);
    const double took = wait_until_running(a, s.reinit_timeout_s, s.http_timeout_s);
    spdlog::info("sensor.configure: sensor RUNNING again after {:.1f} s", took);
}

}  // namespace persontrack::daemon
