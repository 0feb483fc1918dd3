// sensor.*, output.* and log.* keys with their ranges.
#include <boost/asio/ip/address.hpp>

#include "config_keys.h"
#include "persontrack/output/endpoint.h"

namespace persontrack::daemon::detail {
namespace {

#define PT_FIELD(member) \
    [](DaemonConfig & c) -> auto& { return c.member; }

bool is_ip_literal(const std::string& s) {
    boost::system::error_code ec;
    boost::asio::ip::make_address(s, ec);
    return !ec;
}

bool is_multicast(const std::string& s) {
    boost::system::error_code ec;
    const auto a = boost::asio::ip::make_address(s, ec);
    return !ec && a.is_multicast();
}

// An address key that must be an IP literal (or empty when allowed): caught here, not at bind.
Setter ip_key(std::string& (*get)(DaemonConfig&), bool allow_empty, bool multicast = false) {
    return [get, allow_empty, multicast](DaemonConfig& c, const YAML::Node& n, const Place& p) {
        const std::string v = read_string(n, p);
        if (v.empty() ? !allow_empty : !is_ip_literal(v))
            p.fail("expected an IPv4 or IPv6 address, got '" + v + "'");
        if (multicast && !v.empty() && !is_multicast(v))
            p.fail("'" + v + "' is not a multicast address (224.0.0.0/4 or ff00::/8)");
        get(c) = v;
    };
}

Setter endpoint_key(std::string& (*get)(DaemonConfig&), bool allow_empty) {
    return [get, allow_empty](DaemonConfig& c, const YAML::Node& n, const Place& p) {
        const std::string v = read_string(n, p);
        std::string host;
        int port = 0;
        if (!(v.empty() && allow_empty) && !output::split_host_port(v, host, port))
            p.fail("expected HOST:PORT (e.g. 127.0.0.1:7600 or [::1]:7600), got '" + v + "'");
        get(c) = v;
    };
}

}  // namespace

std::vector<Key> daemon_keys() {
    static std::string& (*bind)(DaemonConfig&) = [](DaemonConfig& c) -> std::string& {
        return c.sensor.bind;
    };
    static std::string& (*group)(DaemonConfig&) = [](DaemonConfig& c) -> std::string& {
        return c.sensor.multicast_group;
    };
    static std::string& (*filter)(DaemonConfig&) = [](DaemonConfig& c) -> std::string& {
        return c.sensor.source_filter;
    };
    static std::string& (*listen)(DaemonConfig&) = [](DaemonConfig& c) -> std::string& {
        return c.output.tcp.listen;
    };
    static std::string& (*http_listen)(DaemonConfig&) = [](DaemonConfig& c) -> std::string& {
        return c.output.http.listen;
    };
    return {
        {"sensor.host", string_key(PT_FIELD(sensor.host))},
        {"sensor.metadata",
         [](DaemonConfig& c, const YAML::Node& n, const Place& p) {
             c.sensor.metadata = read_string(n, p);
             c.metadata_where = p.where();
         }},
        {"sensor.lidar_port", int_key(PT_FIELD(sensor.lidar_port), 0, 65535)},
        {"sensor.imu_port", int_key(PT_FIELD(sensor.imu_port), 0, 65535)},
        {"sensor.bind", ip_key(bind, false)},
        {"sensor.multicast_group", ip_key(group, true, true)},
        {"sensor.source_filter", ip_key(filter, true)},
        {"sensor.reuse_port", bool_key(PT_FIELD(sensor.reuse_port))},
        {"sensor.receive_buffer_bytes",
         int_key(PT_FIELD(sensor.receive_buffer_bytes), 65536, 1 << 30)},
        {"sensor.no_data_timeout_s", real_key(PT_FIELD(sensor.no_data_timeout_s), 0.1, 3600.0)},
        {"sensor.http_timeout_s", real_key(PT_FIELD(sensor.http_timeout_s), 0.1, 600.0)},
        {"sensor.scan_queue", int_key(PT_FIELD(sensor.scan_queue), 1, 64)},
        {"output.tcp.listen", endpoint_key(listen, true)},
        {"output.tcp.max_clients", int_key(PT_FIELD(output.tcp.max_clients), 1, 1024)},
        {"output.tcp.queue_lines", int_key(PT_FIELD(output.tcp.queue_lines), 1, 100000)},
        {"output.tcp.disconnect_dropped",
         int_key(PT_FIELD(output.tcp.disconnect_dropped), 1, 100000000)},
        {"output.tcp.send_buffer_bytes",
         int_key(PT_FIELD(output.tcp.send_buffer_bytes), 4096, 1 << 28)},
        {"output.http.listen", endpoint_key(http_listen, true)},
        {"output.http.max_fps", int_key(PT_FIELD(output.http.max_fps), 1, 100)},
        {"output.http.max_clients", int_key(PT_FIELD(output.http.max_clients), 1, 256)},
        {"output.udp.destinations",
         [](DaemonConfig& c, const YAML::Node& n, const Place& p) {
             auto list = read_string_list(n, p);
             for (const auto& d : list) {
                 std::string host;
                 int port = 0;
                 if (!output::split_host_port(d, host, port) || port == 0)
                     p.fail("expected HOST:PORT entries, got '" + d + "'");
             }
             c.output.udp.destinations = std::move(list);
         }},
        {"output.udp.max_datagram_bytes",
         int_key(PT_FIELD(output.udp.max_datagram_bytes), 256, 1472)},
        {"output.udp.multicast_ttl", int_key(PT_FIELD(output.udp.multicast_ttl), 0, 255)},
        {"output.udp.version_interval_s",
         real_key(PT_FIELD(output.udp.version_interval_s), 0.0, 86400.0)},
        {"output.file.path", string_key(PT_FIELD(output.file.path))},
        {"output.file.max_bytes", int_key(PT_FIELD(output.file.max_bytes), 0, 1LL << 50)},
        {"output.file.keep", int_key(PT_FIELD(output.file.keep), 1, 1000)},
        {"output.status_interval_s", real_key(PT_FIELD(output.status_interval_s), 0.05, 3600.0)},
        {"log.level",
         [](DaemonConfig& c, const YAML::Node& n, const Place& p) {
             const std::string v = read_string(n, p);
             static const char* levels[] = {"trace", "debug",    "info", "warn",
                                            "error", "critical", "off"};
             for (const char* l : levels)
                 if (v == l) {
                     c.log.level = v;
                     return;
                 }
             p.fail("unknown level '" + v + "' (trace, debug, info, warn, error, critical, off)");
         }},
    };
}

#undef PT_FIELD

}  // namespace persontrack::daemon::detail
