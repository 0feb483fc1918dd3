// The worker's zone stage (daemon_zones.h).
#include "daemon_zones.h"

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <filesystem>

#include "persontrack/daemon/logging.h"
#include "persontrack/zones/site.h"
#include "persontrack/zones/state_file.h"
#include "persontrack/zones/zone_json.h"

namespace persontrack::daemon {
namespace {

using zones::TrackPoint;

std::vector<TrackPoint> points_of(const std::vector<perception::TrackOutput>& tracks) {
    std::vector<TrackPoint> out;
    out.reserve(tracks.size());
    for (const auto& t : tracks)
        out.push_back({int64_t(t.id), t.x, t.y, t.z, t.state != perception::TrackState::Coasting,
                       t.state == perception::TrackState::Tentative});
    return out;
}

bool same_zone(const zones::Zone& a, const zones::Zone& b) {
    return a.name == b.name && a.kind == b.kind;
}

// The counters (and the totals) of zones that are still there; the tracks' places start afresh.
zones::ZoneState carried(const zones::ZoneSet& old_set, const zones::ZoneState& old,
                         const zones::ZoneSet& fresh) {
    zones::ZoneState s = zones::make_state(fresh);
    for (size_t i = 0; i < fresh.zones.size(); ++i)
        for (size_t j = 0; j < old_set.zones.size(); ++j)
            if (same_zone(fresh.zones[i], old_set.zones[j])) {
                s.interval[i] = old.interval[j];
                s.total[i] = old.total[j];
            }
    s.excluded = old.excluded;
    return s;
}

double unix_s(uint64_t ns) { return double(ns) * 1e-9; }

// "lobby 3, cafe 0" for the count zones the file had.
std::string occupancy_list(const zones::ZoneSet& set, const std::vector<int64_t>& occupancy) {
    std::string out;
    for (size_t i = 0; i < set.zones.size() && i < occupancy.size(); ++i)
        if (set.zones[i].kind == zones::ZoneKind::Count && occupancy[i] >= 0)
            out +=
                (out.empty() ? "" : ", ") + set.zones[i].name + " " + std::to_string(occupancy[i]);
    return out.empty() ? "none recorded" : out;
}

}  // namespace

zones::SitePose site_pose(const SiteConfig& site, const perception::Tilt& tilt) {
    zones::SitePose p = site.pose;
    if (!site.tilt_given && tilt.source != perception::TiltSource::None) {
        p.pitch_deg = tilt.pitch_deg;
        p.roll_deg = tilt.roll_deg;
    }
    return p;
}

const char* site_tilt_from(const SiteConfig& site, const perception::Tilt& tilt) {
    return site.tilt_given ? "site" : perception::to_string(tilt.source);
}

std::string state_file_of(const ZonesConfig& z) {
    if (z.state_file != "auto") return z.state_file;
    const char* dir = std::getenv("STATE_DIRECTORY");  // systemd's StateDirectory=
    if (!dir || !*dir) return "";
    const std::string first = std::string(dir).substr(0, std::string(dir).find(':'));
    return (std::filesystem::path(first) / "zone-totals.json").string();
}

std::string history_db_of(const ZonesConfig& z) {
    if (z.history_db != "auto") return z.history_db;
    const std::string state = state_file_of(z);
    if (state.empty()) return "";
    return (std::filesystem::path(state).parent_path() / "zone-history.sqlite").string();
}

ZoneOutput::ZoneOutput() = default;
ZoneOutput::~ZoneOutput() = default;

void ZoneOutput::configure(const DaemonConfig& c, Clock::time_point now) {
    site_ = c.site;
    show_tentative_ = c.pipeline.report_tentative;
    state_ = configured_ ? carried(zones_, state_, c.zones.set) : zones::make_state(c.zones.set);
    zones_ = c.zones.set;
    const std::string state_file = zones_.zones.empty() ? "" : state_file_of(c.zones);
    if (!configured_ && !state_file.empty()) {
        try {
            std::vector<int64_t> occupancy;
            const int n = zones::restore_totals(state_file, zones_, state_, &occupancy);
            if (n > 0)
                spdlog::info(
                    "zone totals of {} zones continued from {} (occupancy at the save: {}; "
                    "occupancy restarts from the tracks seen)",
                    n, state_file, occupancy_list(zones_, occupancy));
        } catch (const zones::StateFileError& e) {
            spdlog::error("{}; counting from zero (the file is kept as {}.bad)", e.what(),
                          state_file);
            std::error_code ec;
            std::filesystem::rename(state_file, state_file + ".bad", ec);
        }
    }
    state_file_ = state_file;
    history_days_ = c.zones.history_days;
    history_db_ = zones_.zones.empty() || history_days_ <= 0 ? "" : history_db_of(c.zones);
    if (!store_ && (!state_file_.empty() || !history_db_.empty()))
        store_ = std::make_unique<ZoneStore>();
    const auto interval = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(c.output.counts_interval_s));
    if (!configured_ || interval != interval_) {
        interval_ = interval;
        next_counts_ = now + interval_;
        if (!configured_) interval_start_ = now;
    }
    configured_ = true;
}

void ZoneOutput::apply(perception::FrameResult& result, uint64_t host_time_ns) {
    if (site_.set) zones::tracks_to_site(site_pose(site_, result.tilt), result);
    if (zones_.zones.empty()) return;
    std::vector<TrackPoint> points = points_of(result.tracks);
    const std::vector<bool> keep = zones::reported(zones_, state_, points);
    size_t kept = 0;
    for (size_t i = 0; i < points.size(); ++i)
        if (keep[i]) {
            result.tracks[kept] = result.tracks[i];
            points[kept++] = points[i];
        }
    result.tracks.resize(kept);
    points.resize(kept);
    for (const auto& t : points_of(result.tentative)) points.push_back(t);
    if (!show_tentative_) result.tentative.clear();  // asked for by the zones only
    const zones::FrameRef at{result.frame_id, result.sensor_time_ns, host_time_ns};
    for (const auto& e : zones::update(zones_, state_, unix_s(host_time_ns), points))
        events_.push_back(zones::zone_line(zones_, e, at));
}

std::string ZoneOutput::tick(Clock::time_point now, uint64_t host_time_ns) {
    if (zones_.zones.empty() || now < next_counts_) return "";
    const double interval_s = std::chrono::duration<double>(now - interval_start_).count();
    next_counts_ = now + interval_;
    interval_start_ = now;
    const std::string line = zones::counts_line(zones_, state_, host_time_ns, interval_s);
    write_interval(host_time_ns, interval_s);
    zones::next_interval(state_);
    return line;
}

void ZoneOutput::write_interval(uint64_t host_time_ns, double interval_s) {
    if (!store_) return;
    ZoneWrite w;
    if (!state_file_.empty()) {
        w.state_path = state_file_;
        w.state_text = zones::totals_text(zones_, state_, host_time_ns);
    }
    if (!history_db_.empty()) {
        w.history_path = history_db_;
        w.rows = rows_of(host_time_ns, interval_s);
        w.prune_before_s = unix_s(host_time_ns) - history_days_ * 86400;
    }
    store_->submit(std::move(w));
}

std::vector<zones::HistoryRow> ZoneOutput::rows_of(uint64_t host_time_ns, double interval_s) const {
    std::vector<zones::HistoryRow> rows;
    for (size_t i = 0; i < zones_.zones.size(); ++i) {
        const zones::Zone& z = zones_.zones[i];
        if (z.kind == zones::ZoneKind::Exclude) continue;
        const zones::ZoneCounts& c = state_.interval[i];
        rows.push_back({unix_s(host_time_ns) - interval_s, unix_s(host_time_ns), z.name,
                        zones::to_string(z.kind), c.entries, c.exits, zones::occupancy(state_, i),
                        c.visits, c.dwell_sum_s});
    }
    return rows;
}

void ZoneOutput::finish(uint64_t host_time_ns) {
    if (zones_.zones.empty()) return;
    write_interval(host_time_ns,
                   std::chrono::duration<double>(Clock::now() - interval_start_).count());
}

std::optional<ZoneStoreCounters> ZoneOutput::store_counters() const {
    if (!store_) return std::nullopt;
    return store_->counters();
}

}  // namespace persontrack::daemon
