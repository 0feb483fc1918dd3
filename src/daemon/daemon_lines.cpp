// VERSION and STATUS lines: the shared formats of output/track_json.h plus the daemon's own
// fields (timestamp mode, receive counters, pipeline timings), appended after them; and the
// greeting a new TCP client gets (VERSION, then the conditions holding now).
#include <cmath>
#include <nlohmann/json.hpp>

#include "daemon_state.h"
#include "daemon_status.h"
#include "daemon_zones.h"
#include "persontrack/output/track_json.h"

namespace persontrack::daemon {

using OrderedJson = nlohmann::ordered_json;

namespace {

double centi(double v) { return std::round(v * 100) / 100; }

// The estimated mount tilt (issue 14): where it came from, pitch and roll, whether levelled.
void add_tilt(OrderedJson& j, const perception::Tilt& t) {
    j["tilt_source"] = perception::to_string(t.source);
    j["pitch_deg"] = centi(t.pitch_deg);
    j["roll_deg"] = centi(t.roll_deg);
    j["levelled"] = t.applied;
}

}  // namespace

std::string daemon_version_line(const ouster::SensorInfo& info, const std::string& preset,
                                const SiteConfig& site, const perception::Tilt& tilt,
                                bool level_frame) {
    output::VersionInfo v;
    v.release = PERSONTRACK_VERSION_STRING;
    v.sensor = info.prod_line;
    v.lidar_mode = info.lidar_mode;
    v.preset = preset;
    OrderedJson j = OrderedJson::parse(output::version_line(v));
    j["sensor_sn"] = info.prod_sn;
    j["firmware"] = info.fw_rev;
    j["udp_profile_lidar"] = ouster::to_string(info.udp_profile_lidar);
    j["timestamp_mode"] = info.timestamp_mode.empty() ? "unknown" : info.timestamp_mode;
    j["frame"] = site.set ? "site" : level_frame ? "level" : "sensor";
    if (site.set) {  // the pose in use, so a client can go back to the sensor frame
        const zones::SitePose p = site_pose(site, tilt);
        j["site"] = {{"x", p.x},
                     {"y", p.y},
                     {"z", p.z},
                     {"yaw_deg", p.yaw_deg},
                     {"pitch_deg", centi(p.pitch_deg)},
                     {"roll_deg", centi(p.roll_deg)},
                     {"tilt_from", site_tilt_from(site, tilt)}};
    }
    add_tilt(j, tilt);
    return j.dump();
}

std::vector<std::string> Daemon::State::greeting() {
    std::lock_guard<std::mutex> lock(version_mutex);
    std::vector<std::string> lines{version};
    for (const auto& [key, line] : conditions) lines.push_back(line);
    return lines;
}

std::string Daemon::State::version_now() {
    std::lock_guard<std::mutex> lock(version_mutex);
    return version;
}

void Daemon::State::set_condition(const std::string& key, const std::string& error_line) {
    std::lock_guard<std::mutex> lock(version_mutex);
    conditions[key] = error_line;
}

void Daemon::State::clear_condition(const std::string& key) {
    std::lock_guard<std::mutex> lock(version_mutex);
    conditions.erase(key);
}

namespace {

// {"size": n, "status": n, ...}: every packet_check.h reason, zeros included, so a consumer
// sees the full set.
OrderedJson bad_reasons(const ouster::BatcherCounters& b) {
    OrderedJson j = OrderedJson::object();
    for (size_t r = 1; r < size_t(ouster::PacketReject::kCount); ++r)
        j[ouster::reject_reason_name(ouster::PacketReject(r))] =
            ouster::reject_count(b, ouster::PacketReject(r));
    return j;
}

}  // namespace

std::string daemon_status_line(const StatusInputs& s) {
    const auto& b = s.input.batcher;
    output::StatusCounters c;
    c.host_time_ns = s.host_time_ns;
    c.uptime_s = s.uptime_s;
    c.packets = b.packets;
    c.packets_dropped = ouster::bad_packets(b) + b.late_packets;
    c.lost_columns = b.lost_columns;
    c.frames = b.complete_scans;
    c.frames_processed = s.frames_processed;
    c.frames_skipped = s.scans_dropped;
    c.latency_ms_mean = s.latency_ms_mean;
    c.latency_ms_max = s.latency_ms_max;
    c.clients = s.clients;
    c.clients_dropped_lines = s.clients_dropped_lines;
    c.tracks = s.tracks;
    c.background_ready = s.background_ready;
    OrderedJson j = OrderedJson::parse(output::status_line(c));
    const uint64_t cols =
        s.columns_per_packet > 0 ? static_cast<uint64_t>(s.columns_per_packet) : 16;
    j["packets_lost"] = (b.lost_columns + cols - 1) / cols;  // whole packets never received
    j["packets_late"] = b.late_packets;
    j["packets_bad"] = ouster::bad_packets(b);  // the sum of packets_bad_reasons
    j["packets_bad_reasons"] = bad_reasons(b);
    j["imu_packets_bad"] = s.input.imu_bad;  // wrong size or implausible values
    j["packets_filtered"] = s.input.filtered;
    j["imu_packets"] = s.input.imu_packets;
    j["scans_complete"] = b.complete_scans;
    j["scans_incomplete"] = b.incomplete_scans;
    j["scans_mode_mismatch"] = s.input.mode_mismatch_scans;  // stream in another lidar mode
    j["scans_dropped"] = s.scans_dropped;
    j["missed_frames"] = b.missed_frames;      // frame ids that never arrived at all
    j["frame_id_resets"] = b.frame_id_resets;  // LEGACY sensor restarts (ids jumped back)
    j["init_id_changes"] = b.init_id_changes;  // FW 2.x+ sensor restarts
    j["pipeline_ms_median"] = std::round(s.pipeline_ms_median * 100) / 100;
    j["pipeline_ms_max"] = std::round(s.pipeline_ms_max * 100) / 100;
    j["timestamp_mode"] = s.timestamp_mode.empty() ? "unknown" : s.timestamp_mode;
    j["source"] = s.source;
    j["last_packet_age_s"] = std::round(s.last_packet_age_s * 1000) / 1000;
    j["view_moving"] = s.view_moving;
    j["view_moves"] = s.view_moves;
    add_tilt(j, s.tilt);
    if (s.mqtt)
        j["mqtt"] = {{"connected", s.mqtt->connected}, {"published", s.mqtt->published},
                     {"dropped", s.mqtt->dropped},     {"queued", s.mqtt->queued},
                     {"connects", s.mqtt->connects},   {"connect_errors", s.mqtt->connect_errors}};
    if (s.http)
        j["http"] = {{"viewers", s.http->viewers},
                     {"refused", s.http->refused},
                     {"requests", s.http->requests},
                     {"frames_sent", s.http->frames_sent},
                     {"frames_skipped", s.http->frames_skipped},
                     {"viewers_dropped_slow", s.http->viewers_dropped_slow}};
    if (s.zone_store) {
        const ZoneStoreCounters& z = *s.zone_store;
        j["zone_store"] = {{"saves", z.saves},
                           {"save_errors", z.save_errors},
                           {"superseded", z.superseded},
                           {"rows", z.rows},
                           {"history_errors", z.history_errors},
                           {"rows_dropped", z.rows_dropped},
                           {"busy_s", std::round(z.busy_s * 10) / 10}};
    }
    return j.dump();
}

}  // namespace persontrack::daemon
