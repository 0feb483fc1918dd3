// sensor.configure and the values it sets on the sensor (udp_dest, modes, profile).
#include <boost/asio/ip/address.hpp>

#include "config_keys.h"
#include "persontrack/ouster/packet_format.h"

namespace persontrack::daemon::detail {
namespace {

using StringField = std::string& (*)(DaemonConfig&);

// A choice among the sensor's names, or "" (keep the sensor's own).
Setter optional_choice(StringField get, std::vector<std::string> choices) {
    return [get, choices](DaemonConfig& c, const YAML::Node& n, const Place& p) {
        const std::string v = read_string(n, p);
        std::string all;
        for (const auto& ch : choices) {
            if (v == ch || v.empty()) {
                get(c) = v;
                return;
            }
            all += (all.empty() ? "" : ", ") + ch;
        }
        p.fail("unknown value '" + v + "' (expected one of " + all +
               ", or \"\" to keep the sensor's)");
    };
}

// Every lidar profile the decoder reads, by the names of its table (kProfiles).
std::vector<std::string> lidar_profile_names() {
    std::vector<std::string> out;
    for (const ouster::ProfileSpec& spec : ouster::kProfiles) out.emplace_back(spec.name);
    return out;
}

Setter udp_dest_key() {
    return [](DaemonConfig& c, const YAML::Node& n, const Place& p) {
        const std::string v = read_string(n, p);
        boost::system::error_code ec;
        if (v != "auto") boost::asio::ip::make_address(v, ec);
        if (v != "auto" && (v.empty() || ec))
            p.fail("expected auto or an IPv4 or IPv6 address, got '" + v + "'");
        c.sensor.udp_dest = v;
    };
}

}  // namespace

std::vector<Key> sensor_configure_keys() {
    static StringField mode = [](DaemonConfig& c) -> std::string& { return c.sensor.lidar_mode; };
    static StringField ts = [](DaemonConfig& c) -> std::string& { return c.sensor.timestamp_mode; };
    static StringField profile = [](DaemonConfig& c) -> std::string& {
        return c.sensor.udp_profile_lidar;
    };
    return {
        {"sensor.configure", bool_key([](DaemonConfig& c) -> bool& { return c.sensor.configure; })},
        {"sensor.udp_dest", udp_dest_key()},
        {"sensor.lidar_mode",
         optional_choice(mode, {"512x10", "512x20", "1024x10", "1024x20", "2048x10", "4096x5"})},
        {"sensor.timestamp_mode",
         optional_choice(
             ts, {"TIME_FROM_INTERNAL_OSC", "TIME_FROM_SYNC_PULSE_IN", "TIME_FROM_PTP_1588"})},
        {"sensor.udp_profile_lidar", optional_choice(profile, lidar_profile_names())},
        {"sensor.reinit_timeout_s",
         real_key([](DaemonConfig& c) -> double& { return c.sensor.reinit_timeout_s; }, 1.0,
                  600.0)},
    };
}

}  // namespace persontrack::daemon::detail
