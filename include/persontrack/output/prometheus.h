// Prometheus text exposition format (version 0.0.4): metric families, samples and histograms,
// for GET /metrics (docs/live-view.md).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace persontrack::output {

// Cumulative over the daemon's life, as Prometheus expects; `bounds` are the buckets' upper
// edges (ascending), the +Inf bucket is implied.
struct Histogram {
    std::vector<double> bounds;
    std::vector<uint64_t> counts;  // per bucket (not cumulative), bounds.size() + 1
    uint64_t count = 0;
    double sum = 0;
};

Histogram make_histogram(std::vector<double> bounds);
void add(Histogram& h, double value);

enum class MetricKind { Counter, Gauge, Histogram };
const char* to_string(MetricKind kind);  // the TYPE line's word: counter, gauge, histogram

// "# HELP name help\n# TYPE name kind\n".
void family(std::string& out, const std::string& name, MetricKind kind, const std::string& help);
// "name{labels} value\n"; labels already formatted (label_pair), may be empty.
void sample(std::string& out, const std::string& name, const std::string& labels, double value);
// key="value" with the value escaped (\\, \", \n).
std::string label_pair(const std::string& key, const std::string& value);
// A row of a metrics table: one family of one unlabelled sample (the daemon's STATUS figures,
// the live view's counters).
struct MetricRow {
    const char* name;
    MetricKind kind;
    const char* help;
};
// The family line and its one sample.
void single_metric(std::string& out, const MetricRow& row, double value);
// The _bucket, _sum and _count samples of one histogram (the family line comes first).
void histogram_samples(std::string& out, const std::string& name, const std::string& labels,
                       const Histogram& h);

}  // namespace persontrack::output
