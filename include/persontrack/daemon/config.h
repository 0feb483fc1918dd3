// persontrackd's configuration (docs/config.md): plain structs with the defaults of
// config/persontrack.yaml, loaded and validated with yaml-cpp marks.
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "persontrack/perception/params.h"
#include "persontrack/zones/site.h"
#include "persontrack/zones/zones.h"

namespace persontrack::daemon {

// what() is one line: "FILE:LINE:COL: key.path: what is wrong" (exit kExitConfig).
struct ConfigError : std::runtime_error {
    explicit ConfigError(const std::string& what) : std::runtime_error(one_line(what)) {}
    // Control characters echoed from the input (yaml-cpp quotes the bad one) are escaped.
    static std::string one_line(const std::string& s) {
        std::string out;
        for (char ch : s) {
            if (ch == '\n')
                out += "\\n";
            else if (ch == '\r')
                out += "\\r";
            else
                out += (static_cast<unsigned char>(ch) < 0x20 && ch != '\t') ? ' ' : ch;
        }
        return out;
    }
};

struct SensorConfig {
    std::string host;  // sensor hostname/IP; when set, metadata is fetched over HTTP
    std::string metadata = "/etc/persontrack/sensor.json";
    int lidar_port = 7502;
    int imu_port = 7503;
    std::string bind = "0.0.0.0";  // "::" for IPv6 (dual stack)
    std::string multicast_group;   // join this group on both ports when set
    std::string source_filter;     // accept packets only from this address when set
    bool reuse_port = false;       // share the UDP ports (SO_REUSEADDR); on with multicast_group
    int receive_buffer_bytes = 8388608;
    double no_data_timeout_s = 2.0;  // ERROR line when no lidar packet for this long
    double http_timeout_s = 5.0;     // metadata fetch
    int scan_queue = 2;              // complete scans waiting for the pipeline (newest wins)
    // sensor.configure: at start, set these on the sensor (host) over its HTTP API.
    bool configure = false;
    std::string udp_dest = "auto";   // "auto": this host's address on the route to the sensor
    std::string lidar_mode;          // "" keeps the sensor's, e.g. "1024x10"
    std::string timestamp_mode;      // "" keeps the sensor's, e.g. "TIME_FROM_PTP_1588"
    std::string udp_profile_lidar;   // "" keeps the sensor's, e.g. "RNG19_RFL8_SIG16_NIR16"
    double reinit_timeout_s = 60.0;  // wait for the sensor to run again after a change
};

struct TcpConfig {
    std::string listen = "127.0.0.1:7600";  // "" disables; "[::1]:7600" for IPv6
    int max_clients = 16;
    int queue_lines = 256;          // per-client queue; beyond it lines are dropped for that client
    int disconnect_dropped = 1000;  // a client that lost this many lines in a row is closed
    int send_buffer_bytes = 262144;  // SO_SNDBUF per client: bounds kernel memory per client
};

struct UdpConfig {
    std::vector<std::string> destinations;  // "host:port", unicast or multicast
    int max_datagram_bytes = 1472;          // one Ethernet frame of UDP payload
    int multicast_ttl = 1;
    double version_interval_s = 10.0;  // VERSION datagram this often (and at start); 0: at start
};

struct FileConfig {
    std::string path;        // "" disables
    uint64_t max_bytes = 0;  // rotate past this size; 0 never rotates
    int keep = 3;            // rotated files kept: path.1 .. path.N
};

// output.mqtt (docs/mqtt.md): the stream's lines published to a broker.
struct MqttConfig {
    std::string url;  // "mqtt://host:1883" or "mqtts://host:8883"; "" disables
    std::string ca_file, cert_file, key_file;  // mqtts: CA of the broker; optional client cert
    std::string client_id;                     // "": persontrack-SERIAL
    std::string username;                      // "": no login
    std::string password_file;  // the password is its first line (never on the command line)
    std::string topic_prefix;   // "": persontrack/SERIAL
    int queue_messages = 1000;  // QoS 1 lines (zones, counts, errors) held while the broker is away
    int keepalive_s = 30;
    double reconnect_min_s = 0.5;  // backoff, doubling up to reconnect_max_s
    double reconnect_max_s = 30.0;
};

// output.http (docs/live-view.md): the live view's page, /metrics and WebSocket.
struct HttpConfig {
    std::string listen;   // "" disables; "127.0.0.1:7680" (loopback: see docs/live-view.md)
    int max_fps = 10;     // frames a second per viewer, at most
    int max_clients = 8;  // WebSocket viewers; more are refused (503)
};

struct OutputConfig {
    TcpConfig tcp;
    HttpConfig http;
    UdpConfig udp;
    FileConfig file;
    MqttConfig mqtt;
    double status_interval_s = 1.0;
    double counts_interval_s = 60.0;  // COUNTS line (and state file, history row) this often
};

struct LogConfig {
    std::string level = "info";  // trace, debug, info, warn, error, critical, off
};

// site.*: the sensor's pose in the building's frame; tracks are reported in it when set.
struct SiteConfig {
    bool set = false;         // any site.* key given
    bool tilt_given = false;  // site.pitch_deg or site.roll_deg given; else the levelling's
    zones::SitePose pose;
};

// zones.*: the zones file (docs/zones.md) and where the counters are kept.
struct ZonesConfig {
    std::string file;                 // "" no zones
    zones::ZoneSet set;               // loaded from file with the config
    std::string state_file = "auto";  // "auto": $STATE_DIRECTORY/zone-totals.json under systemd
    std::string history_db = "auto";  // "auto": zone-history.sqlite beside the state file
    double history_days = 90;         // history rows older than this are deleted
};

struct DaemonConfig {
    SensorConfig sensor;
    perception::PipelineParams pipeline;
    bool frame_period_set =
        false;  // pipeline.frame_period_s given; else taken from the sensor mode
    OutputConfig output;
    LogConfig log;
    SiteConfig site;
    ZonesConfig zones;
    std::string source = "<defaults>";         // file the config came from, for messages
    std::string metadata_where;                // "FILE:LINE:COL" of sensor.metadata, for messages
    std::map<std::string, std::string> given;  // key path -> value as written (file, then --set)
    std::map<std::string, std::string> where;  // key path -> "FILE:LINE:COL" it was last set at
};

// Keys a SIGHUP cannot apply (sockets, metadata and threads are set up at start: sensor.*,
// output.tcp.listen, output.tcp.send_buffer_bytes) whose value differs in `fresh`.
std::vector<std::string> restart_keys_changed(const DaemonConfig& running,
                                              const DaemonConfig& fresh);

// One "--set key.path=value" override; value is parsed as YAML ("7601", "[a, b]", "true").
struct Override {
    std::string key;
    std::string value;
};
Override parse_override(const std::string& text);  // throws ConfigError without '='

// Loads and validates; an empty path means defaults plus the overrides. Throws ConfigError.
DaemonConfig load_config(const std::string& path, const std::vector<Override>& overrides = {});
DaemonConfig parse_config(const std::string& yaml_text, const std::string& source_name,
                          const std::vector<Override>& overrides = {});

// Checks what a live start needs (metadata file when no sensor host; sensor.configure needs
// the host and fixed ports). Throws.
void check_environment(const DaemonConfig& config);
// output.mqtt.*_file keys (with a url set): each a readable regular file, else ConfigError
// "WHERE: output.mqtt.KEY: cannot read 'FILE': why" (exit 78). The url's form is checked when
// the key is read. For --check-config and the start alike.
void check_mqtt_files(const DaemonConfig& config);

}  // namespace persontrack::daemon
