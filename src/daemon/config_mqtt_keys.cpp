// output.mqtt.* keys (docs/mqtt.md).
#include "config_keys.h"
#include "persontrack/output/mqtt_sink.h"

namespace persontrack::daemon::detail {

#define PT_FIELD(member) \
    [](DaemonConfig & c) -> auto& { return c.member; }

std::vector<Key> mqtt_keys() {
    return {
        {"output.mqtt.url",
         [](DaemonConfig& c, const YAML::Node& n, const Place& p) {
             const std::string v = read_string(n, p);
             output::MqttUrl u;
             if (!v.empty() && !output::parse_mqtt_url(v, u))
                 p.fail("expected mqtt://HOST[:PORT] or mqtts://HOST[:PORT], got '" + v + "'");
             c.output.mqtt.url = v;
         }},
        {"output.mqtt.ca_file", string_key(PT_FIELD(output.mqtt.ca_file))},
        {"output.mqtt.cert_file", string_key(PT_FIELD(output.mqtt.cert_file))},
        {"output.mqtt.key_file", string_key(PT_FIELD(output.mqtt.key_file))},
        {"output.mqtt.client_id", string_key(PT_FIELD(output.mqtt.client_id))},
        {"output.mqtt.username", string_key(PT_FIELD(output.mqtt.username))},
        {"output.mqtt.password_file", string_key(PT_FIELD(output.mqtt.password_file))},
        {"output.mqtt.topic_prefix",
         [](DaemonConfig& c, const YAML::Node& n, const Place& p) {
             const std::string v = read_string(n, p);
             if (v.find_first_of("+#") != std::string::npos || (!v.empty() && v.back() == '/'))
                 p.fail("a topic prefix has no wildcard (+, #) and no trailing '/', got '" + v +
                        "'");
             c.output.mqtt.topic_prefix = v;
         }},
        {"output.mqtt.queue_messages", int_key(PT_FIELD(output.mqtt.queue_messages), 1, 1000000)},
        {"output.mqtt.keepalive_s", int_key(PT_FIELD(output.mqtt.keepalive_s), 5, 3600)},
        {"output.mqtt.reconnect_min_s",
         real_key(PT_FIELD(output.mqtt.reconnect_min_s), 0.01, 3600.0)},
        {"output.mqtt.reconnect_max_s",
         real_key(PT_FIELD(output.mqtt.reconnect_max_s), 0.01, 3600.0)},
    };
}

#undef PT_FIELD

}  // namespace persontrack::daemon::detail
