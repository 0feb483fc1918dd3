// Internal: the worker's zone stage. Before a scan's TRACKS line: tracks into the site frame and
// exclude zones applied; after it: the scan's ZONE lines; every output.counts_interval_s a
// COUNTS line, the totals saved to the state file and a row per zone appended to the history.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "persontrack/daemon/config.h"
#include "persontrack/perception/frame_result.h"
#include "persontrack/zones/engine.h"

namespace persontrack::daemon {}  // namespace persontrack::daemon
namespace persontrack::zones {
class HistoryDb;
}  // namespace persontrack::zones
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

private:
    void write_interval(uint64_t host_time_ns, double interval_s);
    void save(uint64_t host_time_ns);

    zones::SitePose pose_;
    bool site_ = false;
    zones::ZoneSet zones_;
    zones::ZoneState state_;
    std::string state_file_;
    std::unique_ptr<zones::HistoryDb> history_;
    double history_days_ = 90;
    bool configured_ = false;
    Clock::duration interval_{};
    Clock::time_point next_counts_{};
    Clock::time_point interval_start_{};
    std::vector<std::string> events_;
};

// "auto" state file: $STATE_DIRECTORY/zone-totals.json (systemd's StateDirectory=), else none.
std::string state_file_of(const ZonesConfig& z);
std::string history_db_of(const ZonesConfig& z);

}  // namespace persontrack::daemon
