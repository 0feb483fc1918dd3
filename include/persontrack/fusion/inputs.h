// Where the fusion's lines come from: MQTT topics of the daemons (libmosquitto, its own loop
// thread) or TCP streams (`host:port`, one thread each, reconnecting). Every line is stamped
// with the host's steady time on arrival and put in one bounded queue: a burst beyond it is
// dropped and counted, never waited for.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

struct mosquitto;

namespace persontrack::fusion {

double steady_now_s();

struct InLine {
    std::string source;  // MQTT: the topic prefix ("persontrack/SN"); TCP: "host:port"
    std::string topic;   // MQTT: the last topic level ("tracks", "version", "status"); TCP: ""
    std::string text;
    double rx_s = 0;
};

class LineQueue {
public:
    explicit LineQueue(size_t max_lines = 20000) : max_(max_lines) {}
    void push(InLine line);
    // Waits up to timeout_s for lines; returns all queued.
    std::vector<InLine> take(double timeout_s);
    void wake();
    uint64_t dropped() const { return dropped_.load(); }

private:
    std::mutex mu_;
    std::condition_variable cv_;
    std::deque<InLine> q_;
    size_t max_;
    bool woken_ = false;
    std::atomic<uint64_t> dropped_{0};
};

struct MqttInputOptions {
    std::string host = "127.0.0.1";
    int port = 1883;
    std::string filter = "persontrack/+";  // + .../tracks, .../version, .../status
    std::string ignore_prefix;             // the fusion's own topics
    std::string client_id, username, password;
};

class MqttInput {
public:
    MqttInput(const MqttInputOptions& o, LineQueue& q);  // connects (and reconnects) itself
    ~MqttInput();
    MqttInput(const MqttInput&) = delete;
    MqttInput& operator=(const MqttInput&) = delete;
    bool connected() const { return connected_.load(); }

private:
    static void on_connect(mosquitto*, void* self, int rc);
    static void on_message(mosquitto*, void* self, const void* msg);
    MqttInputOptions o_;
    LineQueue& q_;
    mosquitto* m_ = nullptr;
    std::atomic<bool> connected_{false};
};

class TcpInput {
public:
    TcpInput(const std::string& host_port, LineQueue& q);  // throws on a bad address
    ~TcpInput();
    TcpInput(const TcpInput&) = delete;
    TcpInput& operator=(const TcpInput&) = delete;

private:
    void run();
    std::string name_;
    std::string host_;
    int port_ = 0;
    LineQueue& q_;
    std::atomic<bool> stop_{false};
    std::thread thread_;
};

}  // namespace persontrack::fusion
