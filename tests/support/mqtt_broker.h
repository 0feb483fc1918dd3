// Test helper: Debian's mosquitto broker on a free loopback port with its own config file in a
// scratch folder (stopped, restarted on the same port with its persistence, killed), and a
// libmosquitto subscriber that records what arrives. Tests skip when mosquitto is absent.
#pragma once

#include <arpa/inet.h>
#include <mosquitto.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "../daemon/process.h"

namespace pt_test {

inline std::string mosquitto_bin() {
    for (const char* p : {"/usr/sbin/mosquitto", "/usr/bin/mosquitto"})
        if (std::filesystem::exists(p)) return p;
    return "";
}

// Skips the test case on a host without the broker (PT_SKIP, support/paths.h, which the test
// includes; the benchmarks do not); call it before any check.
#define PT_REQUIRE_MOSQUITTO()                                                    \
    do {                                                                          \
        if (pt_test::mosquitto_bin().empty())                                     \
            PT_SKIP("mosquitto is not installed (tools/install-deps brings it)"); \
    } while (0)

// A port nothing listens on now (the kernel's choice, released at once).
inline int free_tcp_port() {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t len = sizeof a;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    ::close(fd);
    return ntohs(a.sin_port);
}

inline bool port_accepts(int port) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    ::close(fd);
    return ok;
}

template <typename Pred>
bool wait_until(Pred pred, double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
        if (pred()) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return pred();
}

class Broker {
public:
    // `listeners`: extra lines after the plain listener (a TLS listener, auth settings).
    explicit Broker(const std::filesystem::path& dir, const std::string& extra = "")
        : dir_(dir), port_(free_tcp_port()) {
        std::ofstream conf(dir_ / "mosquitto.conf");
        conf << "user root\npersistence true\npersistence_location " << dir_.string() << "/\n"
             << "log_dest stderr\nlog_type all\nper_listener_settings false\n"
             << "listener " << port_ << " 127.0.0.1\n"
             << (extra.find("allow_anonymous") == std::string::npos ? "allow_anonymous true\n" : "")
             << extra;
    }
    int port() const { return port_; }
    std::string url() const { return "mqtt://127.0.0.1:" + std::to_string(port_); }
    // Starts (again, same port and persistence); false when it does not accept within 5 s.
    bool start(int wait_port = 0) {
        child_ = std::make_unique<Child>(
            std::vector<std::string>{mosquitto_bin(), "-c", (dir_ / "mosquitto.conf").string()},
            (dir_ / ("broker-" + std::to_string(++starts_) + ".log")).string());
        const int p = wait_port ? wait_port : port_;
        return child_->started() && wait_until([&] { return port_accepts(p); }, 5.0);
    }
    void stop() {  // SIGTERM: the broker saves its persistence (sessions, queued QoS 1)
        if (!child_) return;
        child_->signal(SIGTERM);
        child_->wait(5.0);
        child_.reset();
    }
    void pause() { child_->signal(SIGSTOP); }  // a broker that accepts nothing more
    void resume() { child_->signal(SIGCONT); }
    std::string log() const { return child_ ? child_->log() : ""; }
    pid_t pid() const { return child_ ? child_->pid() : -1; }
    ~Broker() {
        if (child_) {
            child_->signal(SIGCONT);
            stop();
        }
    }

private:
    std::filesystem::path dir_;
    int port_;
    int starts_ = 0;
    std::unique_ptr<Child> child_;
};

struct Received {
    std::string topic, payload;
    int qos = 0;
    bool retain = false;
};

// Subscribes to `filter` at QoS 1; a fixed id with clean_session false keeps its session (and
// the broker's queue of QoS 1 messages for it) across a broker restart.
class Subscriber {
public:
    Subscriber(int port, const std::string& filter, const std::string& id = "",
               const std::string& user = "", const std::string& password = "")
        : filter_(filter) {
        mosquitto_lib_init();
        m_ = mosquitto_new(id.empty() ? nullptr : id.c_str(), id.empty(), this);
        if (!user.empty()) mosquitto_username_pw_set(m_, user.c_str(), password.c_str());
        mosquitto_reconnect_delay_set(m_, 0.1, 0.5, false);
        mosquitto_connect_callback_set(m_, [](mosquitto* m, void* self, int rc) {
            auto* s = static_cast<Subscriber*>(self);
            if (rc == 0) mosquitto_subscribe(m, nullptr, s->filter_.c_str(), 1);
        });
        mosquitto_subscribe_callback_set(m_, [](mosquitto*, void* self, int, int, const int*) {
            static_cast<Subscriber*>(self)->subscribed_ = true;
        });
        mosquitto_message_callback_set(
            m_, [](mosquitto*, void* self, const mosquitto_message* msg) {
                auto* s = static_cast<Subscriber*>(self);
                std::lock_guard<std::mutex> lock(s->mu_);
                s->got_.push_back({msg->topic,
                                   std::string(static_cast<const char*>(msg->payload),
                                               static_cast<size_t>(msg->payloadlen)),
                                   msg->qos, msg->retain});
                ++s->total_;
            });
        mosquitto_connect(m_, "127.0.0.1", port, 5);
        mosquitto_loop_start(m_);
    }
    ~Subscriber() {
        mosquitto_disconnect(m_);
        mosquitto_loop_stop(m_, true);
        mosquitto_destroy(m_);
    }
    bool wait_subscribed(double timeout_s) {
        return wait_until([&] { return subscribed_.load(); }, timeout_s);
    }
    std::vector<Received> got() {
        std::lock_guard<std::mutex> lock(mu_);
        return got_;
    }
    std::vector<Received> on(const std::string& topic) {
        std::vector<Received> out;
        for (auto& r : got())
            if (r.topic == topic) out.push_back(r);
        return out;
    }
    size_t total() const { return total_.load(); }  // messages received, cheap to poll
    bool wait_count(const std::string& topic, size_t n, double timeout_s) {
        return wait_until([&] { return on(topic).size() >= n; }, timeout_s);
    }

private:
    std::string filter_;
    mosquitto* m_ = nullptr;
    std::atomic<bool> subscribed_{false};
    std::atomic<size_t> total_{0};
    std::mutex mu_;
    std::vector<Received> got_;
};

}  // namespace pt_test
