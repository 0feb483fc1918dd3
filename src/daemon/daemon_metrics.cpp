// GET /metrics, the daemon's part (daemon_live.h): the STATUS figures by one table, the zones'
// counts and occupancy, the pipeline's timings as histograms.
#include <nlohmann/json.hpp>

#include "daemon_live.h"
#include "persontrack/zones/engine.h"

namespace persontrack::daemon {
namespace {

using Json = nlohmann::json;
using output::family;
using output::label_pair;
using output::sample;

// STATUS key -> metric: Prometheus names carry base units (seconds) and counters end in _total.
struct StatusMetric {
    const char* key;
    output::MetricRow row;
    double scale = 1;
};
constexpr auto C = output::MetricKind::Counter, G = output::MetricKind::Gauge;

constexpr StatusMetric kStatusMetrics[] = {
    {"uptime_s", {"persontrack_uptime_seconds", G, "Time since the daemon started"}},
    {"packets", {"persontrack_lidar_packets_total", C, "Lidar packets received"}},
    {"packets_dropped",
     {"persontrack_packets_dropped_total", C, "Lidar packets not used (bad or late)"}},
    {"packets_lost", {"persontrack_packets_lost_total", C, "Lidar packets never received"}},
    {"packets_late", {"persontrack_packets_late_total", C, "Lidar packets too late"}},
    {"packets_bad", {"persontrack_packets_bad_total", C, "Lidar packets malformed"}},
    {"packets_filtered",
     {"persontrack_packets_filtered_total", C,
      "Datagrams from other sources (sensor.source_filter)"}},
    {"imu_packets", {"persontrack_imu_packets_total", C, "IMU packets received"}},
    {"imu_packets_bad", {"persontrack_imu_packets_bad_total", C, "IMU packets malformed"}},
    {"lost_columns", {"persontrack_lost_columns_total", C, "Columns never received"}},
    {"scans_complete", {"persontrack_scans_complete_total", C, "Complete scans"}},
    {"scans_incomplete", {"persontrack_scans_incomplete_total", C, "Incomplete scans"}},
    {"scans_mode_mismatch",
     {"persontrack_scans_mode_mismatch_total", C,
      "Scans in another lidar mode than the metadata's"}},
    {"scans_dropped",
     {"persontrack_scans_dropped_total", C, "Scans the pipeline had no time for (newest wins)"}},
    {"missed_frames", {"persontrack_missed_frames_total", C, "Frame ids never seen"}},
    {"frame_id_resets", {"persontrack_frame_id_resets_total", C, "Frame id jumps back"}},
    {"init_id_changes", {"persontrack_init_id_changes_total", C, "Sensor restarts"}},
    {"frames_processed", {"persontrack_frames_processed_total", C, "Scans through the pipeline"}},
    {"clients", {"persontrack_tcp_clients", G, "Track stream clients connected"}},
    {"clients_dropped_lines",
     {"persontrack_tcp_dropped_lines_total", C, "Lines slow stream clients lost"}},
    {"tracks", {"persontrack_tracks", G, "Tracks in the last scan"}},
    {"background_ready", {"persontrack_background_ready", G, "1 once the model is built"}},
    {"view_moving", {"persontrack_view_moving", G, "1 while the sensor's view moves"}},
    {"view_moves", {"persontrack_view_moves_total", C, "Times the view began to move"}},
    {"pitch_deg", {"persontrack_tilt_pitch_degrees", G, "Estimated sensor pitch"}},
    {"roll_deg", {"persontrack_tilt_roll_degrees", G, "Estimated sensor roll"}},
    {"levelled", {"persontrack_tilt_levelled", G, "1 when the scans are levelled"}},
    {"last_packet_age_s",
     {"persontrack_last_packet_age_seconds", G, "Time since the last lidar datagram"}},
    {"latency_ms_mean",
     {"persontrack_status_latency_mean_seconds", G, "Mean latency over the last STATUS period"},
     1e-3},
    {"latency_ms_max",
     {"persontrack_status_latency_max_seconds", G, "Largest latency over the last STATUS period"},
     1e-3},
    {"pipeline_ms_median",
     {"persontrack_status_pipeline_median_seconds", G,
      "Median pipeline time over the last STATUS period"},
     1e-3},
    {"pipeline_ms_max",
     {"persontrack_status_pipeline_max_seconds", G,
      "Largest pipeline time over the last STATUS period"},
     1e-3},
};

double value_of(const Json& v) {
    if (v.is_boolean()) return v.get<bool>() ? 1 : 0;
    return v.get<double>();
}

void status_metrics(std::string& out, const Json& s) {
    if (!s.is_object()) return;
    for (const StatusMetric& m : kStatusMetrics) {
        const auto it = s.find(m.key);
        if (it == s.end() || !(it->is_number() || it->is_boolean())) continue;
        output::single_metric(out, m.row, value_of(*it) * m.scale);
    }
    const auto reasons = s.find("packets_bad_reasons");
    if (reasons != s.end() && reasons->is_object() && !reasons->empty()) {
        family(out, "persontrack_packets_bad_reason_total", C, "Malformed lidar packets by reason");
        for (const auto& [why, n] : reasons->items())
            if (n.is_number())
                sample(out, "persontrack_packets_bad_reason_total", label_pair("reason", why),
                       value_of(n));
    }
}

void zone_metrics(std::string& out, const ZoneOutput& z) {
    const zones::ZoneSet& set = z.zone_set();
    const zones::ZoneState& state = z.zone_state();
    if (set.zones.empty()) return;
    const auto labels = [&](size_t i) {
        return label_pair("zone", set.zones[i].name) + "," +
               label_pair("kind", zones::to_string(set.zones[i].kind));
    };
    family(out, "persontrack_zone_occupancy", G, "Tracks inside a count zone now");
    for (size_t i = 0; i < set.zones.size(); ++i)
        if (set.zones[i].kind == zones::ZoneKind::Count)
            sample(out, "persontrack_zone_occupancy", labels(i),
                   double(zones::occupancy(state, i)));
    family(out, "persontrack_zone_entries_total", C, "Entries (count zones), in (lines)");
    for (size_t i = 0; i < set.zones.size() && i < state.total.size(); ++i)
        sample(out, "persontrack_zone_entries_total", labels(i), double(state.total[i].entries));
    family(out, "persontrack_zone_exits_total", C, "Exits (count zones), out (lines)");
    for (size_t i = 0; i < set.zones.size() && i < state.total.size(); ++i)
        sample(out, "persontrack_zone_exits_total", labels(i), double(state.total[i].exits));
}

void timing_metrics(std::string& out, const LiveTimings& t) {
    family(out, "persontrack_pipeline_seconds", output::MetricKind::Histogram,
           "Time of one scan through the method (projection and pipeline)");
    output::histogram_samples(out, "persontrack_pipeline_seconds", "", t.pipeline);
    family(out, "persontrack_latency_seconds", output::MetricKind::Histogram,
           "From the scan's last packet to its TRACKS line");
    output::histogram_samples(out, "persontrack_latency_seconds", "", t.latency);
    family(out, "persontrack_stage_seconds", output::MetricKind::Histogram,
           "Time of each pipeline stage per scan");
    for (const auto& [stage, h] : t.stages)
        output::histogram_samples(out, "persontrack_stage_seconds", label_pair("stage", stage), h);
}

}  // namespace

LiveTimings make_live_timings() {
    const std::vector<double> bounds = {0.0005, 0.001, 0.002, 0.005, 0.01, 0.02,
                                        0.05,   0.1,   0.2,   0.5,   1.0};
    LiveTimings t;
    t.pipeline = output::make_histogram(bounds);
    t.latency = output::make_histogram(bounds);
    for (const char* s : {"view_motion", "voxelize", "background", "segmentation", "classification",
                          "tracking", "upkeep"})
        t.stages[s] = output::make_histogram(bounds);
    return t;
}

std::string daemon_metrics_text(const std::string& status_json, const LiveTimings& timings,
                                const LiveScene& scene) {
    std::string out;
    family(out, "persontrack_info", G, "The sensor the daemon reads (always 1)");
    sample(out, "persontrack_info",
           label_pair("model", scene.sensor.prod_line) + "," +
               label_pair("mode", scene.sensor.lidar_mode) + "," +
               label_pair("version", PERSONTRACK_VERSION_STRING),
           1);
    status_metrics(out, Json::parse(status_json, nullptr, false));
    zone_metrics(out, scene.zones);
    timing_metrics(out, timings);
    return out;
}

}  // namespace persontrack::daemon
