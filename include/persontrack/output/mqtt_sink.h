// Publishes the stream's lines to an MQTT broker (docs/mqtt.md): each line goes to the topic of
// its class under a prefix. TRACKS QoS 0 (dropped while disconnected or the socket is backed
// up), ZONE / COUNTS / ERROR QoS 1 held in a bounded queue until the broker acknowledges them
// (resent after a reconnect), STATUS and VERSION retained, the last will "offline" on .../status.
// One thread of its own runs libmosquitto's loop, connects and reconnects with backoff; the
// caller's publish() only appends under a mutex and rings an eventfd: a broker that is down or slow
// never blocks the pipeline.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

struct mosquitto;

namespace persontrack::output {

// Where a line goes: one row each of the topic table in mqtt_sink.cpp.
enum class MqttTopic { tracks, zones, counts, status, errors, version, kCount };

// The topic of a stream line by its "class" field; nullopt for a line of no known class.
std::optional<MqttTopic> mqtt_topic_of_line(const std::string& line);
const char* mqtt_topic_suffix(MqttTopic t);  // "tracks", "zones", ...
int mqtt_topic_qos(MqttTopic t);

// "mqtt://host[:port]" (1883) or "mqtts://host[:port]" (8883, TLS). False on anything else.
struct MqttUrl {
    std::string host;
    int port = 1883;
    bool tls = false;
};
bool parse_mqtt_url(const std::string& url, MqttUrl& out);

struct MqttSinkOptions {
    MqttUrl broker;
    std::string ca_file;    // mqtts: the CA that signed the broker's certificate
    std::string cert_file;  // mqtts: optional client certificate and key
    std::string key_file;
    std::string client_id;         // unique per broker
    std::string username;          // empty: no authentication
    std::string password;          // read from a file by the caller, never from the command line
    std::string topic_prefix;      // "persontrack/SERIAL": topics are PREFIX/tracks, ...
    size_t queue_messages = 1000;  // QoS 1 messages held (unacknowledged + waiting)
    int keepalive_s = 30;
    double reconnect_min_s = 0.5;  // backoff doubles from this after each failed attempt
    double reconnect_max_s = 30.0;
};

struct MqttCounters {
    bool connected = false;
    uint64_t published = 0;       // handed to the broker (QoS 1: acknowledged)
    uint64_t dropped = 0;         // lines not published: QoS 0 while down, QoS 1 queue full
    uint64_t queued = 0;          // QoS 1 messages held now
    uint64_t connects = 0;        // connections the broker accepted
    uint64_t connect_errors = 0;  // attempts that failed or that the broker refused
};

// A connection came up (up) or an attempt failed or the connection was lost (!up).
struct MqttEvent {
    bool up = false;
    std::string text;
};

class MqttSink {
public:
    // Starts the thread; the first connection is tried at once (a broker that is down is
    // retried with backoff, never an error here).
    explicit MqttSink(MqttSinkOptions options);
    // Publishes "offline" retained on .../status, disconnects cleanly (at most ~1 s to flush).
    ~MqttSink();
    MqttSink(const MqttSink&) = delete;
    MqttSink& operator=(const MqttSink&) = delete;

    void publish_line(const std::string& line);  // by its class; unknown classes ignored
    void publish(MqttTopic topic, const std::string& payload);
    MqttCounters counters() const;
    // Connection events since the last call ("connected to ...", "... refused: not
    // authorised"), for the caller's log; at most a few are kept.
    std::vector<MqttEvent> take_events();
    const std::string& topic_prefix() const { return o_.topic_prefix; }

private:
    struct Message {
        MqttTopic topic;
        std::string payload;
    };
    using Clock = std::chrono::steady_clock;

    bool hold(MqttTopic t, const std::string& payload);
    void wake();
    int turn(int timeout_ms);
    void run();
    void start_connect();
    void lost(const std::string& why);
    void pump();
    void shut_down();
    bool send(const Message& m, int* mid);
    void event(bool up, const std::string& text);
    std::string topic(MqttTopic t) const;
    static void on_connect(mosquitto*, void* self, int rc);
    static void on_publish(mosquitto*, void* self, int mid);

    MqttSinkOptions o_;
    std::string url_;  // for messages
    // Shared with the caller's thread (under mu_).
    mutable std::mutex mu_;
    std::condition_variable cv_;
    std::deque<Message> reliable_;  // QoS 1, not yet handed to libmosquitto
    std::deque<Message> fast_;      // QoS 0 tracks waiting for the next loop turn (few)
    std::optional<std::string> status_, version_;  // latest; republished on each connect
    bool status_new_ = false, version_new_ = false;
    std::vector<MqttEvent> events_;
    MqttCounters c_;
    bool stop_ = false;
    int wake_fd_ = -1;  // eventfd: a new line ends the thread's poll()
    // The thread's own.
    mosquitto* mosq_ = nullptr;
    bool connected_ = false;
    Clock::time_point attempt_started_{}, next_attempt_{};
    double backoff_s_ = 0;
    std::string refused_;                          // the broker's CONNACK refusal of this attempt
    int acked_other_ = -1;                         // the last acknowledged mid not in unacked_
    std::deque<std::pair<int, Message>> unacked_;  // handed over, waiting for PUBACK
    std::thread thread_;
};

}  // namespace persontrack::output
