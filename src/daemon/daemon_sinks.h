// Internal: the worker's line outputs other than TCP (UDP, file, MQTT), rebuilt on reload when
// their settings change. Their readers never see a TCP greeting, so the VERSION line reaches them
// here: first in each file, and on UDP at start, every version_interval_s and when it changes.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "persontrack/daemon/config.h"
#include "persontrack/output/file_sink.h"
#include "persontrack/output/mqtt_sink.h"
#include "persontrack/output/udp_publisher.h"
#include "persontrack/perception/frame_result.h"

namespace persontrack::daemon {

class Sinks {
public:
    using Clock = std::chrono::steady_clock;

    // Throws std::runtime_error for a destination or file that cannot be used. A new UDP
    // publisher or file gets `version` first.
    // `serial` names the default MQTT topic prefix and client id.
    void configure(const OutputConfig& o, const std::string& version,
                   const std::string& serial = "");
    // A changed VERSION (sensor restart, new preset): sent and written now.
    void set_version(const std::string& version);
    // The periodic VERSION datagram, when due; MQTT connection events to the log.
    void tick(Clock::time_point now);

    void line(const std::string& line);  // STATUS / ERROR to both
    void frame(const perception::FrameResult& result, const std::string& line, uint64_t time_ns,
               double latency_ms);  // TRACKS: split for UDP, whole to the file
    void flush();
    std::optional<output::MqttCounters> mqtt_counters() const;

private:
    void send_version(Clock::time_point now);

    std::unique_ptr<output::UdpPublisher> udp_;
    std::unique_ptr<output::FileSink> file_;
    UdpConfig udp_config_;
    FileConfig file_config_;
    std::unique_ptr<output::MqttSink> mqtt_;
    output::MqttSinkOptions mqtt_options_;
    std::string version_;
    Clock::time_point next_version_{};
};

// output.mqtt as the sink's options: defaults from the sensor serial, the password read from
// its file. Throws std::runtime_error naming the key for a file that cannot be read.
output::MqttSinkOptions mqtt_options(const MqttConfig& m, const std::string& serial);

}  // namespace persontrack::daemon
