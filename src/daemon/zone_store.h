// Internal: the zone state file and counts history written off the pipeline worker. The worker
// hands over the newest totals text and the interval's rows (never blocking: a mutex and a
// condition variable); this thread does the fsyncs and SQLite. A slow or failing disk is
// counted and logged (rate-limited); the newest totals supersede unwritten ones and rows past
// a bound are dropped, so a stuck disk costs memory of one file and kMaxRows rows at most.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "persontrack/zones/history.h"

namespace persontrack::daemon {

struct ZoneStoreCounters {
    uint64_t saves = 0, save_errors = 0;    // state file writes done / failed
    uint64_t superseded = 0;                // totals replaced by newer ones before written
    uint64_t rows = 0, history_errors = 0;  // history rows appended / failed appends
    uint64_t rows_dropped = 0;              // past kMaxRows while the disk was stuck
    double busy_s = 0;                      // how long the write in progress has taken
};

// One hand-over: "" paths write nothing.
struct ZoneWrite {
    std::string state_path, state_text;
    std::string history_path;
    std::vector<zones::HistoryRow> rows;
    double prune_before_s = 0;  // history rows that ended before this are deleted
};

class ZoneStore {
public:
    static constexpr size_t kMaxRows = 100000;
    ZoneStore();
    // Waits up to kStopWait for what is pending; a write stuck longer is left to its thread.
    ~ZoneStore();
    ZoneStore(const ZoneStore&) = delete;
    ZoneStore& operator=(const ZoneStore&) = delete;

    void submit(ZoneWrite w);
    ZoneStoreCounters counters() const;
    // True once everything submitted so far is written (or failed), within `wait`.
    bool drain(std::chrono::milliseconds wait);

    struct Shared;  // the queue and counters, kept alive by the thread (zone_store.cpp)

private:
    std::shared_ptr<Shared> shared_;
    std::thread thread_;
};

}  // namespace persontrack::daemon
