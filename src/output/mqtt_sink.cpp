// The MQTT sink (mqtt_sink.h). libmosquitto is driven from this sink's own thread (poll() on
// its socket and an eventfd the caller rings, then mosquitto_loop_read/write/misc), not with
// mosquitto_loop_start(): the thread owns the client outright, so the
// pipeline's thread never enters libmosquitto, the QoS 1 queue and its bound are ours, and a
// refused or lost connection is always retried (libmosquitto's own loop gives up on TLS and
// authentication errors). Each connection attempt gets a fresh client; the QoS 1 messages it
// left unacknowledged are resent first on the next one.
// (mosquitto_new() sets SIGPIPE to SIG_IGN for the process: its sockets are written with
// write(2), and a broker closing on us must be an error here, never the daemon's death.)
#include "persontrack/output/mqtt_sink.h"

#include <mosquitto.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <mutex>

namespace persontrack::output {
namespace {

struct TopicRow {
    MqttTopic topic;
    const char* line_class;  // the stream line's "class"
    const char* suffix;
    int qos;
    bool retain;
};

// One table for the fact "which line goes where, how".
constexpr TopicRow kTopics[] = {
    {MqttTopic::tracks, "TRACKS", "tracks", 0, false},
    {MqttTopic::zones, "ZONE", "zones", 1, false},
    {MqttTopic::counts, "COUNTS", "counts", 1, false},
    {MqttTopic::status, "STATUS", "status", 0, true},
    {MqttTopic::errors, "ERROR", "errors", 1, false},
    {MqttTopic::version, "VERSION", "version", 1, true},
};

const TopicRow& row(MqttTopic t) { return kTopics[static_cast<size_t>(t)]; }

constexpr const char* kOffline = R"({"class":"STATUS","state":"offline"})";
constexpr size_t kInflight = 100;  // QoS 1 messages handed to libmosquitto at once
constexpr size_t kFastQueue = 8;   // TRACKS waiting for the next loop turn
constexpr size_t kEvents = 8;      // connection events kept for the caller's log
constexpr int kLoopMs = 100;       // a turn without socket activity or a new line: keep-alive
constexpr double kConnectTimeoutS = 10.0;

void lib_init() {
    static std::once_flag once;
    std::call_once(once, [] { mosquitto_lib_init(); });
}

std::string error_text(int rc) {
    if (rc == MOSQ_ERR_ERRNO) return std::strerror(errno);
    return mosquitto_strerror(rc);
}

std::string seconds(double s) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g s", s);
    return buf;
}

}  // namespace

std::optional<MqttTopic> mqtt_topic_of_line(const std::string& line) {
    // Our lines all start {"class":"NAME",...} (track_json.h): no JSON parse on the hot path.
    static const std::string key = "\"class\":\"";
    const size_t k = line.find(key);
    if (k == std::string::npos || k > 8) return std::nullopt;
    const size_t b = k + key.size();
    const size_t e = line.find('"', b);
    if (e == std::string::npos) return std::nullopt;
    const std::string cls = line.substr(b, e - b);
    for (const auto& r : kTopics)
        if (cls == r.line_class) return r.topic;
    return std::nullopt;
}

const char* mqtt_topic_suffix(MqttTopic t) { return row(t).suffix; }
int mqtt_topic_qos(MqttTopic t) { return row(t).qos; }

bool parse_mqtt_url(const std::string& url, MqttUrl& out) {
    MqttUrl u;
    std::string rest;
    if (url.rfind("mqtt://", 0) == 0) {
        rest = url.substr(7);
    } else if (url.rfind("mqtts://", 0) == 0) {
        rest = url.substr(8);
        u.tls = true;
        u.port = 8883;
    } else {
        return false;
    }
    if (!rest.empty() && rest.back() == '/') rest.pop_back();
    std::string host = rest;
    if (!rest.empty() && rest.front() == '[') {  // [v6]:port
        const size_t close = rest.find(']');
        if (close == std::string::npos) return false;
        host = rest.substr(1, close - 1);
        rest = rest.substr(close + 1);
        if (!rest.empty() && rest.front() != ':') return false;
    } else if (const size_t colon = rest.find(':'); colon != std::string::npos) {
        host = rest.substr(0, colon);
        rest = rest.substr(colon);
    } else {
        rest.clear();
    }
    if (!rest.empty()) {  // ":PORT"
        const std::string p = rest.substr(1);
        if (p.empty() || p.size() > 5 || p.find_first_not_of("0123456789") != std::string::npos)
            return false;
        u.port = std::stoi(p);
        if (u.port < 1 || u.port > 65535) return false;
    }
    if (host.empty() || host.find_first_of("/?#@ ") != std::string::npos) return false;
    u.host = host;
    out = u;
    return true;
}

MqttSink::MqttSink(MqttSinkOptions options) : o_(std::move(options)) {
    lib_init();
    url_ = std::string(o_.broker.tls ? "mqtts://" : "mqtt://") + o_.broker.host + ":" +
           std::to_string(o_.broker.port);
    backoff_s_ = o_.reconnect_min_s;
    wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    if (wake_fd_ < 0)
        throw std::runtime_error(std::string("mqtt: eventfd: ") + std::strerror(errno));
    thread_ = std::thread([this] { run(); });
}

MqttSink::~MqttSink() {
    {
        std::lock_guard<std::mutex> lock(mu_);
        stop_ = true;
    }
    cv_.notify_all();
    wake();
    thread_.join();
    ::close(wake_fd_);
}

std::string MqttSink::topic(MqttTopic t) const { return o_.topic_prefix + "/" + row(t).suffix; }

void MqttSink::publish_line(const std::string& line) {
    if (const auto t = mqtt_topic_of_line(line)) publish(*t, line);
}

void MqttSink::publish(MqttTopic t, const std::string& payload) {
    if (hold(t, payload)) wake();
}

// The line into its slot or queue; false when it was dropped (nothing for the thread to do).
bool MqttSink::hold(MqttTopic t, const std::string& payload) {
    std::lock_guard<std::mutex> lock(mu_);
    if (t == MqttTopic::status) {
        status_ = payload;
        status_new_ = true;
    } else if (t == MqttTopic::version) {
        version_ = payload;
        version_new_ = true;
    } else if (row(t).qos == 0) {
        if (!c_.connected) {
            ++c_.dropped;  // no one to send it to: tracks are live or not at all
            return false;
        }
        if (fast_.size() >= kFastQueue) {
            fast_.pop_front();
            ++c_.dropped;
        }
        fast_.push_back({t, payload});
    } else {
        if (c_.queued >= o_.queue_messages) {
            ++c_.dropped;  // the bound: a broker away for long loses the newest, counted
            return false;
        }
        reliable_.push_back({t, payload});
        ++c_.queued;
    }
    return true;
}

MqttCounters MqttSink::counters() const {
    std::lock_guard<std::mutex> lock(mu_);
    return c_;
}

std::vector<MqttEvent> MqttSink::take_events() {
    std::lock_guard<std::mutex> lock(mu_);
    std::vector<MqttEvent> out;
    out.swap(events_);
    return out;
}

void MqttSink::event(bool up, const std::string& text) {
    std::lock_guard<std::mutex> lock(mu_);
    if (events_.size() >= kEvents) events_.erase(events_.begin());  // the newest say most
    events_.push_back({up, "mqtt: " + text});
}

void MqttSink::on_connect(mosquitto*, void* self, int rc) {
    auto* s = static_cast<MqttSink*>(self);
    if (rc != 0) {
        s->refused_ = mosquitto_connack_string(rc);
        return;  // the broker closes; the loop turn fails and lost() retries later
    }
    s->connected_ = true;
    s->backoff_s_ = s->o_.reconnect_min_s;
    {
        std::lock_guard<std::mutex> lock(s->mu_);
        s->c_.connected = true;
        ++s->c_.connects;
        s->status_new_ = s->status_.has_value();  // retained values again: the broker may be new
        s->version_new_ = s->version_.has_value();
    }
    s->event(true, "connected to " + s->url_ + " as " + s->o_.client_id + ", topics " +
                       s->o_.topic_prefix + "/...");
}

void MqttSink::on_publish(mosquitto*, void* self, int mid) {
    auto* s = static_cast<MqttSink*>(self);
    auto& u = s->unacked_;
    const auto it =
        std::find_if(u.begin(), u.end(), [mid](const auto& p) { return p.first == mid; });
    if (it == u.end()) {  // QoS 0, a retained value or the last "offline"
        s->acked_other_ = mid;
        return;
    }
    u.erase(it);
    std::lock_guard<std::mutex> lock(s->mu_);
    ++s->c_.published;
    --s->c_.queued;
}

void MqttSink::start_connect() {
    attempt_started_ = Clock::now();
    refused_.clear();
    mosq_ = mosquitto_new(o_.client_id.empty() ? nullptr : o_.client_id.c_str(), true, this);
    if (!mosq_) return lost("cannot create the client: out of memory");
    mosquitto_int_option(mosq_, MOSQ_OPT_PROTOCOL_VERSION, MQTT_PROTOCOL_V311);
    mosquitto_max_inflight_messages_set(mosq_, kInflight);
    mosquitto_connect_callback_set(mosq_, &MqttSink::on_connect);
    mosquitto_publish_callback_set(mosq_, &MqttSink::on_publish);
    int rc = MOSQ_ERR_SUCCESS;
    if (!o_.username.empty())
        rc = mosquitto_username_pw_set(mosq_, o_.username.c_str(),
                                       o_.password.empty() ? nullptr : o_.password.c_str());
    if (rc == MOSQ_ERR_SUCCESS && o_.broker.tls)
        rc = mosquitto_tls_set(mosq_, o_.ca_file.empty() ? nullptr : o_.ca_file.c_str(),
                               o_.ca_file.empty() ? "/etc/ssl/certs" : nullptr,
                               o_.cert_file.empty() ? nullptr : o_.cert_file.c_str(),
                               o_.key_file.empty() ? nullptr : o_.key_file.c_str(), nullptr);
    if (rc != MOSQ_ERR_SUCCESS) return lost("TLS or login settings: " + error_text(rc));
    const std::string status = topic(MqttTopic::status);
    mosquitto_will_set(mosq_, status.c_str(), static_cast<int>(std::strlen(kOffline)), kOffline, 1,
                       true);
    rc = mosquitto_connect_async(mosq_, o_.broker.host.c_str(), o_.broker.port, o_.keepalive_s);
    if (rc != MOSQ_ERR_SUCCESS) return lost("cannot connect: " + error_text(rc));
}

void MqttSink::lost(const std::string& why) {
    if (mosq_) mosquitto_destroy(mosq_);
    mosq_ = nullptr;
    const bool was_connected = connected_;
    connected_ = false;
    std::string text = url_ + ": " + why;
    {
        std::lock_guard<std::mutex> lock(mu_);
        // Unacknowledged messages go first again, in their order.
        for (auto it = unacked_.rbegin(); it != unacked_.rend(); ++it)
            reliable_.push_front(std::move(it->second));
        unacked_.clear();
        c_.connected = false;
        if (!was_connected) ++c_.connect_errors;
        c_.dropped += fast_.size();
        fast_.clear();
        if (c_.queued > 0) text += "; " + std::to_string(c_.queued) + " QoS 1 messages kept";
    }
    event(false, text + "; retrying in " + seconds(backoff_s_));
    next_attempt_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                       std::chrono::duration<double>(backoff_s_));
    backoff_s_ = std::min(o_.reconnect_max_s, backoff_s_ * 2);
}

bool MqttSink::send(const Message& m, int* mid) {
    const TopicRow& r = row(m.topic);
    const std::string t = topic(m.topic);
    const int rc = mosquitto_publish(mosq_, mid, t.c_str(), static_cast<int>(m.payload.size()),
                                     m.payload.data(), r.qos, r.retain);
    return rc == MOSQ_ERR_SUCCESS;
}

// One loop turn's sending: retained values, tracks, then QoS 1 up to the in-flight bound.
void MqttSink::pump() {
    std::vector<Message> now;
    std::deque<Message> fast;
    {
        std::lock_guard<std::mutex> lock(mu_);
        if (version_new_) now.push_back({MqttTopic::version, *version_});
        if (status_new_) now.push_back({MqttTopic::status, *status_});
        version_new_ = status_new_ = false;
        fast.swap(fast_);
    }
    bool ok = true;
    uint64_t sent = 0, dropped = 0;
    for (const auto& m : now) ok = ok && send(m, nullptr);
    for (const auto& m : fast) {
        // A socket still backed up means a slow broker: tracks are dropped, not piled up.
        if (!ok || mosquitto_want_write(mosq_)) {
            ++dropped;
            continue;
        }
        ok = send(m, nullptr);
        ++(ok ? sent : dropped);
    }
    while (ok && unacked_.size() < kInflight) {
        Message m;
        {
            std::lock_guard<std::mutex> lock(mu_);
            if (reliable_.empty()) break;
            m = std::move(reliable_.front());
            reliable_.pop_front();
        }
        int mid = 0;
        ok = send(m, &mid);
        unacked_.emplace_back(mid, std::move(m));  // on failure: kept, resent by lost()
    }
    if (sent || dropped) {
        std::lock_guard<std::mutex> lock(mu_);
        c_.published += sent;
        c_.dropped += dropped;
    }
    if (!ok) lost("publish failed: connection lost");
}

// One turn of the client: wait for the socket, a new line (the eventfd) or the timeout, then
// let libmosquitto read (harmless without data; TLS may hold decrypted bytes poll cannot see),
// write what is pending, and keep the connection alive.
int MqttSink::turn(int timeout_ms) {
    const int sock = mosquitto_socket(mosq_);
    if (sock < 0) return MOSQ_ERR_NO_CONN;
    pollfd p[2] = {
        {sock, static_cast<short>(POLLIN | (mosquitto_want_write(mosq_) ? POLLOUT : 0)), 0},
        {wake_fd_, POLLIN, 0}};
    if (::poll(p, 2, timeout_ms) < 0 && errno != EINTR) return MOSQ_ERR_ERRNO;
    if (p[1].revents & POLLIN) {
        uint64_t n = 0;
        if (::read(wake_fd_, &n, sizeof n) < 0) {
        }  // nothing to do: the ring only ends the wait
    }
    int rc = mosquitto_loop_read(mosq_, 1);
    if (rc == MOSQ_ERR_SUCCESS && mosquitto_want_write(mosq_)) rc = mosquitto_loop_write(mosq_, 1);
    if (rc == MOSQ_ERR_SUCCESS) rc = mosquitto_loop_misc(mosq_);
    return rc;
}

void MqttSink::wake() {
    const uint64_t one = 1;
    if (::write(wake_fd_, &one, sizeof one) < 0) {
    }  // EAGAIN: the counter is full, so the thread is awake anyway
}

void MqttSink::run() {
    std::unique_lock<std::mutex> lock(mu_);
    while (!stop_) {
        if (!mosq_) {
            if (cv_.wait_until(lock, next_attempt_, [this] { return stop_; })) break;
            lock.unlock();
            start_connect();
            lock.lock();
            continue;
        }
        lock.unlock();
        const int rc = turn(kLoopMs);
        if (rc != MOSQ_ERR_SUCCESS) {
            lost(!refused_.empty() ? "connection refused: " + refused_
                 : connected_      ? "connection lost: " + error_text(rc)
                                   : "cannot connect: " + error_text(rc));
        } else if (connected_) {
            pump();
        } else if (Clock::now() - attempt_started_ >
                   std::chrono::duration<double>(kConnectTimeoutS)) {
            lost("no answer from the broker within " + seconds(kConnectTimeoutS));
        }
        lock.lock();
    }
    lock.unlock();
    shut_down();
}

// A clean stop: what is queued gets up to a second, then "offline" replaces the retained
// status (a clean disconnect sends no will).
void MqttSink::shut_down() {
    if (!mosq_ || !connected_) {
        if (mosq_) mosquitto_destroy(mosq_);
        mosq_ = nullptr;
        return;
    }
    const auto end = Clock::now() + std::chrono::seconds(1);
    auto pending = [this] {
        std::lock_guard<std::mutex> lock(mu_);
        return !reliable_.empty();
    };
    while (connected_ && (pending() || !unacked_.empty()) && Clock::now() < end) {
        if (turn(kLoopMs) != MOSQ_ERR_SUCCESS) break;
        pump();
    }
    int mid = 0;
    const std::string status = topic(MqttTopic::status);
    if (mosq_ &&
        mosquitto_publish(mosq_, &mid, status.c_str(), static_cast<int>(std::strlen(kOffline)),
                          kOffline, 1, true) == MOSQ_ERR_SUCCESS) {
        while (acked_other_ != mid && Clock::now() < end + std::chrono::milliseconds(500))
            if (turn(kLoopMs) != MOSQ_ERR_SUCCESS) break;
    }
    if (mosq_) {
        mosquitto_disconnect(mosq_);
        turn(0);
        mosquitto_destroy(mosq_);
    }
    mosq_ = nullptr;
}

}  // namespace persontrack::output
