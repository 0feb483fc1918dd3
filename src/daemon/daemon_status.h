// Internal: what a STATUS line is built from, and the per-period timing window.
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "daemon_state.h"
#include "persontrack/numeric.h"
#include "persontrack/output/http_server.h"
#include "persontrack/output/mqtt_sink.h"
#include "zone_store.h"

namespace persontrack::daemon {

struct StatusInputs {
    uint64_t host_time_ns = 0;
    double uptime_s = 0;
    InputCounters input;
    uint64_t frames_processed = 0, scans_dropped = 0, clients_dropped_lines = 0;
    double latency_ms_mean = 0, latency_ms_max = 0, pipeline_ms_median = 0, pipeline_ms_max = 0;
    int clients = 0, tracks = 0, columns_per_packet = 16;
    bool background_ready = false;
    bool view_moving = false;  // the sensor's view moves (issue 20): no tracks meanwhile
    int view_moves = 0;        // times it began to move since the start
    perception::Tilt tilt;     // the mount's estimated tilt (issue 14)
    std::string timestamp_mode, source;
    double last_packet_age_s = 0;  // since the last datagram on the lidar port (or the start)
    std::optional<output::MqttCounters> mqtt;  // when output.mqtt.url is set
    std::optional<output::HttpCounters> http;  // when output.http.listen is set
    std::optional<ZoneStoreCounters> zone_store;  // when a zone state file or history is set
};

std::string daemon_status_line(const StatusInputs& inputs);

// Samples of one STATUS period (a few dozen at 10-20 Hz): median and max when asked.
class Window {
public:
    void add(double v) { values_.push_back(v); }
    double median() const { return persontrack::median(values_); }
    double max() const {
        return values_.empty() ? 0 : *std::max_element(values_.begin(), values_.end());
    }
    double mean() const {
        double s = 0;
        for (double x : values_) s += x;
        return values_.empty() ? 0 : s / values_.size();
    }
    void clear() { values_.clear(); }

private:
    std::vector<double> values_;
};

}  // namespace persontrack::daemon
