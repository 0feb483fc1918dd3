// site.*, zones.* and output.counts_interval_s (docs/zones.md).
#include "config_keys.h"

namespace persontrack::daemon::detail {
namespace {

#define PT_FIELD(member) \
    [](DaemonConfig & c) -> auto& { return c.member; }

// A pose value: setting any of them puts the tracks into the site frame.
// `tilt`: pitch or roll, which then replace the levelling's estimate (docs/zones.md).
Setter site_key(double& (*get)(DaemonConfig&), double lo, double hi, bool tilt = false) {
    return [get, lo, hi, tilt](DaemonConfig& c, const YAML::Node& n, const Place& p) {
        get(c) = read_double(n, p, lo, hi);
        c.site.set = true;
        c.site.tilt_given = c.site.tilt_given || tilt;
    };
}

// Reads the zones file now, so a bad one fails the start, --check-config and a reload alike.
void zones_file(DaemonConfig& c, const YAML::Node& n, const Place& p) {
    c.zones.file = read_string(n, p);
    c.zones.set = zones::ZoneSet{};
    if (c.zones.file.empty()) return;
    try {
        c.zones.set = zones::load_zones(c.zones.file);
    } catch (const zones::ZoneFileError& e) {
        p.fail(e.what());
    }
}

}  // namespace

std::vector<Key> zone_keys() {
    static double& (*x)(DaemonConfig&) = [](DaemonConfig& c) -> double& { return c.site.pose.x; };
    static double& (*y)(DaemonConfig&) = [](DaemonConfig& c) -> double& { return c.site.pose.y; };
    static double& (*z)(DaemonConfig&) = [](DaemonConfig& c) -> double& { return c.site.pose.z; };
    static double& (*yaw)(DaemonConfig&) = [](DaemonConfig& c) -> double& {
        return c.site.pose.yaw_deg;
    };
    static double& (*pitch)(DaemonConfig&) = [](DaemonConfig& c) -> double& {
        return c.site.pose.pitch_deg;
    };
    static double& (*roll)(DaemonConfig&) = [](DaemonConfig& c) -> double& {
        return c.site.pose.roll_deg;
    };
    return {
        {"site.x", site_key(x, -1e5, 1e5)},
        {"site.y", site_key(y, -1e5, 1e5)},
        {"site.z", site_key(z, -1e4, 1e4)},
        {"site.yaw_deg", site_key(yaw, -360, 360)},
        {"site.pitch_deg", site_key(pitch, -90, 90, true)},
        {"site.roll_deg", site_key(roll, -180, 180, true)},
        {"zones.file", zones_file},
        {"zones.state_file", string_key(PT_FIELD(zones.state_file))},
        {"zones.history_db", string_key(PT_FIELD(zones.history_db))},
        {"zones.history_days", real_key(PT_FIELD(zones.history_days), 0.0, 36500.0)},
        {"output.counts_interval_s", real_key(PT_FIELD(output.counts_interval_s), 0.1, 86400.0)},
    };
}

#undef PT_FIELD

}  // namespace persontrack::daemon::detail
