// The worker's UDP and file outputs (daemon_sinks.h).
#include "daemon_sinks.h"

#include <fstream>
#include <tuple>

#include "persontrack/daemon/logging.h"

namespace persontrack::daemon {
namespace {

auto mqtt_tie(const output::MqttSinkOptions& m) {
    return std::tie(m.broker.host, m.broker.port, m.broker.tls, m.ca_file, m.cert_file, m.key_file,
                    m.client_id, m.username, m.password, m.topic_prefix, m.queue_messages,
                    m.keepalive_s, m.reconnect_min_s, m.reconnect_max_s);
}

}  // namespace

output::MqttSinkOptions mqtt_options(const MqttConfig& m, const std::string& serial) {
    output::MqttSinkOptions o;
    if (!output::parse_mqtt_url(m.url, o.broker))
        throw std::runtime_error("output.mqtt.url: not an mqtt:// or mqtts:// URL: '" + m.url +
                                 "'");
    const std::string sn = serial.empty() ? "unknown" : serial;
    o.ca_file = m.ca_file;
    o.cert_file = m.cert_file;
    o.key_file = m.key_file;
    o.client_id = m.client_id.empty() ? "persontrack-" + sn : m.client_id;
    o.username = m.username;
    if (!m.password_file.empty()) {
        std::ifstream in(m.password_file);
        if (!in || !std::getline(in, o.password))
            throw std::runtime_error("output.mqtt.password_file: cannot read '" + m.password_file +
                                     "'");
        if (!o.password.empty() && o.password.back() == '\r') o.password.pop_back();
    }
    const std::pair<const char*, const std::string*> files[] = {
        {"output.mqtt.ca_file", &m.ca_file},
        {"output.mqtt.cert_file", &m.cert_file},
        {"output.mqtt.key_file", &m.key_file}};
    for (const auto& [key, f] : files)  // gone since the start's check_mqtt_files, or on reload
        if (!f->empty() && !std::ifstream(*f))
            throw std::runtime_error(std::string(key) + ": cannot read '" + *f + "'");
    o.topic_prefix = m.topic_prefix.empty() ? "persontrack/" + sn : m.topic_prefix;
    o.queue_messages = static_cast<size_t>(m.queue_messages);
    o.keepalive_s = m.keepalive_s;
    o.reconnect_min_s = m.reconnect_min_s;
    o.reconnect_max_s = std::max(m.reconnect_min_s, m.reconnect_max_s);
    return o;
}

void Sinks::configure(const OutputConfig& o, const std::string& version,
                      const std::string& serial) {
    const bool new_udp = !udp_ || o.udp.destinations != udp_config_.destinations ||
                         o.udp.max_datagram_bytes != udp_config_.max_datagram_bytes ||
                         o.udp.multicast_ttl != udp_config_.multicast_ttl;
    if (new_udp)
        udp_ = std::make_unique<output::UdpPublisher>(output::UdpPublisherOptions{
            o.udp.destinations, static_cast<size_t>(o.udp.max_datagram_bytes),
            o.udp.multicast_ttl});
    udp_config_ = o.udp;
    const bool new_file = o.file.path != file_config_.path ||
                          o.file.max_bytes != file_config_.max_bytes ||
                          o.file.keep != file_config_.keep;
    if (new_file) {
        file_.reset();
        if (!o.file.path.empty())
            file_ = std::make_unique<output::FileSink>(
                output::FileSinkOptions{o.file.path, o.file.max_bytes, o.file.keep, version});
        file_config_ = o.file;
    }
    // Compared as options, so a reload also follows a password file's new content.
    std::optional<output::MqttSinkOptions> mo;
    if (!o.mqtt.url.empty()) mo = mqtt_options(o.mqtt, serial);
    const bool new_mqtt =
        mo.has_value() != (mqtt_ != nullptr) || (mo && mqtt_tie(*mo) != mqtt_tie(mqtt_options_));
    if (new_mqtt) {
        mqtt_.reset();  // a clean goodbye to the old broker first
        if (mo) {
            mqtt_ = std::make_unique<output::MqttSink>(*mo);
            mqtt_options_ = *mo;
        }
    }
    const bool changed = version != version_;
    version_ = version;
    if (new_udp || changed) send_version(Clock::now());  // new destinations learn it first
    if (mqtt_ && (new_mqtt || changed)) mqtt_->publish(output::MqttTopic::version, version_);
    if (changed && file_ && !new_file) file_->set_header(version);
}

void Sinks::set_version(const std::string& version) {
    if (version == version_) return;
    version_ = version;
    send_version(Clock::now());
    if (file_) file_->set_header(version);
    if (mqtt_) mqtt_->publish(output::MqttTopic::version, version_);
}

void Sinks::tick(Clock::time_point now) {
    if (udp_config_.version_interval_s > 0 && now >= next_version_) send_version(now);
    if (!mqtt_) return;
    for (const auto& e : mqtt_->take_events()) {
        if (e.up)
            log_limited(spdlog::level::info, "mqtt-up", e.text);
        else
            log_limited(spdlog::level::err, "mqtt-down", e.text);
    }
}

void Sinks::send_version(Clock::time_point now) {
    if (udp_) udp_->send_line(version_);
    next_version_ = now + std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double>(udp_config_.version_interval_s));
}

void Sinks::line(const std::string& line) {
    if (udp_) udp_->send_line(line);
    if (file_) file_->write(line);
    if (mqtt_) mqtt_->publish_line(line);
}

void Sinks::frame(const perception::FrameResult& result, const std::string& line, uint64_t time_ns,
                  double latency_ms) {
    if (file_) file_->write(line);
    if (udp_) udp_->send_frame(result, time_ns, latency_ms);
    if (file_) file_->flush();
    if (mqtt_) mqtt_->publish(output::MqttTopic::tracks, line);
}

void Sinks::flush() {
    if (file_) file_->flush();
}

std::optional<output::MqttCounters> Sinks::mqtt_counters() const {
    if (!mqtt_) return std::nullopt;
    return mqtt_->counters();
}

}  // namespace persontrack::daemon
