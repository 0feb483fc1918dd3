// Internal: the worker's zone stage. Before a scan's TRACKS line: tracks into the site frame and
// exclude zones applied; after it: the scan's ZONE lines; every output.counts_interval_s a
// COUNTS line, then the totals and a row per zone handed to the ZoneStore's thread (the worker
// never waits for a disk).
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "persontrack/daemon/config.h"
#include "persontrack/perception/frame_result.h"
#include "persontrack/zones/engine.h"
#include "zone_store.h"

namespace persontrack::daemon {

class ZoneOutput {
public:
    using Clock = std::chrono::steady_clock;
    ZoneOutput();
    ~ZoneOutput();

    // At start and on reload: zones, site, interval, state file. The first call restores the
    // totals; a reload keeps the counters of zones with the same name and kind.
    void configure(const DaemonConfig& c, Clock::time_point now);
    // Site frame, exclude zones, then the zone events of this scan (taken by events()).
    void apply(perception::FrameResult& result, uint64_t host_time_ns);
    std::vector<std::string> take_events() { return std::move(events_); }
    // The COUNTS line when one is due ("" otherwise); saves state and history then.
    std::string tick(Clock::time_point now, uint64_t host_time_ns);
    // At stop: the part of the interval up to now into the history, then the totals saved.
    void finish(uint64_t host_time_ns);
    const zones::ZoneSet& zone_set() const { return zones_; }
    const zones::ZoneState& zone_state() const { return state_; }
    // The writer's counters (STATUS "zone_store") while a state file or history is set.
    std::optional<ZoneStoreCounters> store_counters() const;

private:
    void write_interval(uint64_t host_time_ns, double interval_s);
    std::vector<zones::HistoryRow> rows_of(uint64_t host_time_ns, double interval_s) const;

    SiteConfig site_;
    zones::ZoneSet zones_;
    zones::ZoneState state_;
    std::string state_file_;
    std::string history_db_;
    std::unique_ptr<ZoneStore> store_;
    double history_days_ = 90;
    bool configured_ = false;
    bool show_tentative_ = false;  // pipeline.report_tentative asked by the user, not by zones
    Clock::duration interval_{};
    Clock::time_point next_counts_{};
    Clock::time_point interval_start_{};
    std::vector<std::string> events_;
};

// The pose tracks reach the site frame with (docs/zones.md): site.pitch_deg / roll_deg when
// either is given, else the levelling's estimate (docs/tilt.md) once there is one, else level.
zones::SitePose site_pose(const SiteConfig& site, const perception::Tilt& tilt);
// Where that pitch and roll came from: "site", "imu", "floor" or "none".
const char* site_tilt_from(const SiteConfig& site, const perception::Tilt& tilt);

// "auto" state file: $STATE_DIRECTORY/zone-totals.json (systemd's StateDirectory=), else none.
std::string state_file_of(const ZonesConfig& z);
std::string history_db_of(const ZonesConfig& z);

}  // namespace persontrack::daemon
