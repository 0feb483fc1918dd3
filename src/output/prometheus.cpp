// Prometheus text exposition (prometheus.h).
#include "persontrack/output/prometheus.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>

#include "persontrack/output/http_server.h"

namespace persontrack::output {
namespace {

std::string number(double v) {
    if (std::isnan(v)) return "NaN";
    if (std::isinf(v)) return v > 0 ? "+Inf" : "-Inf";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.15g", v);  // the short form when it reads back exactly
    if (std::strtod(buf, nullptr) != v) std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

std::string with(const std::string& labels, const std::string& more) {
    return labels.empty() ? more : labels + "," + more;
}

}  // namespace

Histogram make_histogram(std::vector<double> bounds) {
    Histogram h;
    h.bounds = std::move(bounds);
    h.counts.assign(h.bounds.size() + 1, 0);
    return h;
}

void add(Histogram& h, double value) {
    size_t i = 0;
    while (i < h.bounds.size() && value > h.bounds[i]) ++i;
    ++h.counts[i];
    ++h.count;
    h.sum += value;
}

const char* to_string(MetricKind kind) {
    switch (kind) {
        case MetricKind::Counter:
            return "counter";
        case MetricKind::Gauge:
            return "gauge";
        case MetricKind::Histogram:
            return "histogram";
    }
    return "untyped";
}

void family(std::string& out, const std::string& name, MetricKind kind, const std::string& help) {
    out += "# HELP " + name + " " + help + "\n# TYPE " + name + " " + to_string(kind) + "\n";
}

void sample(std::string& out, const std::string& name, const std::string& labels, double value) {
    out += name;
    if (!labels.empty()) out += "{" + labels + "}";
    out += " " + number(value) + "\n";
}

std::string label_pair(const std::string& key, const std::string& value) {
    std::string v;
    for (char c : value) {
        if (c == '\\' || c == '"') v += '\\';
        if (c == '\n') {
            v += "\\n";
            continue;
        }
        v += c;
    }
    return key + "=\"" + v + "\"";
}

void single_metric(std::string& out, const MetricRow& row, double value) {
    family(out, row.name, row.kind, row.help);
    sample(out, row.name, "", value);
}

void histogram_samples(std::string& out, const std::string& name, const std::string& labels,
                       const Histogram& h) {
    uint64_t cumulative = 0;
    for (size_t i = 0; i < h.counts.size(); ++i) {
        cumulative += h.counts[i];
        const std::string le = i < h.bounds.size() ? number(h.bounds[i]) : "+Inf";
        sample(out, name + "_bucket", with(labels, label_pair("le", le)), double(cumulative));
    }
    sample(out, name + "_sum", labels, h.sum);
    sample(out, name + "_count", labels, double(h.count));
}

std::string http_metrics_text(const HttpCounters& c) {
    constexpr auto C = MetricKind::Counter, G = MetricKind::Gauge;
    const std::pair<MetricRow, double> rows[] = {
        {{"persontrack_http_requests_total", C, "HTTP requests read"}, double(c.requests)},
        {{"persontrack_http_not_found_total", C, "Requests for unknown paths (404)"},
         double(c.not_found)},
        {{"persontrack_http_bad_requests_total", C,
          "Requests that were not a readable GET (400, 405)"},
         double(c.bad_requests)},
        {{"persontrack_http_refused_total", C,
          "Viewers over output.http.max_clients (503) and connections over the cap"},
         double(c.refused)},
        {{"persontrack_http_viewers", G, "Live-view WebSocket viewers connected"},
         double(c.viewers)},
        {{"persontrack_http_viewers_accepted_total", C, "Live-view viewers accepted"},
         double(c.viewers_accepted)},
        {{"persontrack_http_viewers_dropped_slow_total", C,
          "Viewers closed because their socket did not drain"},
         double(c.viewers_dropped_slow)},
        {{"persontrack_http_frames_sent_total", C, "Frames sent to viewers"},
         double(c.frames_sent)},
        {{"persontrack_http_frames_skipped_total", C,
          "Frames a viewer never got because a newer one replaced them"},
         double(c.frames_skipped)},
        {{"persontrack_http_sent_bytes_total", C, "WebSocket payload bytes sent"},
         double(c.bytes_sent)},
        {{"persontrack_http_queued_bytes", G, "Frame bytes held for viewers now"},
         double(c.queued_bytes)},
        {{"persontrack_http_queued_bytes_max", G, "The most frame bytes ever held for viewers"},
         double(c.queued_bytes_max)},
        {{"persontrack_http_messages_ignored_total", C,
          "Messages viewers sent (discarded: read-only)"},
         double(c.messages_ignored)},
    };
    std::string out;
    for (const auto& [row, value] : rows) single_metric(out, row, value);
    return out;
}

}  // namespace persontrack::output
