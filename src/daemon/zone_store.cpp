// The zone state file and history writer thread (zone_store.h).
#include "zone_store.h"

#include <pthread.h>
#include <spdlog/spdlog.h>

#include "persontrack/daemon/logging.h"
#include "persontrack/zones/state_file.h"

namespace persontrack::daemon {

using Steady = std::chrono::steady_clock;

// A stop waits this long for the last totals; a disk stuck longer does not hold the exit.
constexpr std::chrono::seconds kStopWait{5};

struct ZoneStore::Shared {
    mutable std::mutex mutex;
    std::condition_variable work, done;
    ZoneWrite pending;
    bool has_state = false, stop = false;
    uint64_t submitted = 0, finished = 0;  // hand-overs, and those written or failed
    bool busy = false;
    Steady::time_point busy_since;
    ZoneStoreCounters counters;

    bool has_work() const { return has_state || !pending.rows.empty(); }
};

namespace {

using Shared = ZoneStore::Shared;

// The history database of the writer thread, opened on first use and when its path changes.
struct HistoryHandle {
    std::string path;
    std::unique_ptr<zones::HistoryDb> db;

    zones::HistoryDb* open(const std::string& p) {
        if (p != path || !db) {
            db.reset();
            path = p;
            db = std::make_unique<zones::HistoryDb>(p);  // throws HistoryError
        }
        return db.get();
    }
};

void write_state(Shared& s, const ZoneWrite& w) {
    try {
        zones::write_atomically(w.state_path, w.state_text);
        std::lock_guard<std::mutex> lock(s.mutex);
        ++s.counters.saves;
    } catch (const zones::StateFileError& e) {
        log_limited(spdlog::level::err, "zone-state", e.what());
        std::lock_guard<std::mutex> lock(s.mutex);
        ++s.counters.save_errors;
    }
}

void write_history(Shared& s, HistoryHandle& h, const ZoneWrite& w) {
    try {
        zones::HistoryDb* db = h.open(w.history_path);
        db->append(w.rows);
        db->prune(w.prune_before_s);
        std::lock_guard<std::mutex> lock(s.mutex);
        s.counters.rows += w.rows.size();
    } catch (const zones::HistoryError& e) {
        h.db.reset();  // opened again next time: the disk may be back
        log_limited(spdlog::level::err, "zone-history", e.what());
        std::lock_guard<std::mutex> lock(s.mutex);
        ++s.counters.history_errors;
    }
}

// Takes what is pending (the newest totals, every row) or returns false at stop.
bool take(Shared& s, ZoneWrite& job, bool& state, uint64_t& seq) {
    std::unique_lock<std::mutex> lock(s.mutex);
    s.work.wait(lock, [&] { return s.stop || s.has_work(); });
    if (!s.has_work()) return false;
    job = std::move(s.pending);
    s.pending = ZoneWrite{};
    state = s.has_state;
    s.has_state = false;
    seq = s.submitted;
    s.busy = true;
    s.busy_since = Steady::now();
    return true;
}

void run(const std::shared_ptr<Shared>& shared) {
    pthread_setname_np(pthread_self(), "pt-zone-store");
    Shared& s = *shared;
    HistoryHandle history;
    ZoneWrite job;
    bool state = false;
    uint64_t seq = 0;
    while (take(s, job, state, seq)) {
        if (state && !job.state_path.empty()) write_state(s, job);
        if (!job.rows.empty() && !job.history_path.empty()) write_history(s, history, job);
        {
            std::lock_guard<std::mutex> lock(s.mutex);
            s.busy = false;
            s.finished = seq;
        }
        s.done.notify_all();
    }
}

}  // namespace

ZoneStore::ZoneStore() : shared_(std::make_shared<Shared>()) {
    thread_ = std::thread([shared = shared_] { run(shared); });
}

ZoneStore::~ZoneStore() {
    {
        std::lock_guard<std::mutex> lock(shared_->mutex);
        shared_->stop = true;
    }
    shared_->work.notify_all();
    if (drain(std::chrono::duration_cast<std::chrono::milliseconds>(kStopWait))) {
        thread_.join();
        return;
    }
    spdlog::error(
        "zone store: a write of the zone totals or history has not finished in {} s; stopping "
        "without it (the totals of the last intervals may be lost)",
        kStopWait.count());
    thread_.detach();  // it holds its own Shared; the process exits around it
}

void ZoneStore::submit(ZoneWrite w) {
    {
        std::lock_guard<std::mutex> lock(shared_->mutex);
        Shared& s = *shared_;
        const bool rows = !w.history_path.empty() && !w.rows.empty();
        if (w.state_path.empty() && !rows) return;
        if (!w.state_path.empty()) {
            if (s.has_state) ++s.counters.superseded;
            s.pending.state_path = std::move(w.state_path);
            s.pending.state_text = std::move(w.state_text);
            s.has_state = true;
        }
        if (rows) {
            const size_t room = kMaxRows - std::min(kMaxRows, s.pending.rows.size());
            const size_t kept = std::min(room, w.rows.size());
            s.counters.rows_dropped += w.rows.size() - kept;
            s.pending.rows.insert(s.pending.rows.end(), w.rows.begin(), w.rows.begin() + kept);
            s.pending.history_path = std::move(w.history_path);
            s.pending.prune_before_s = w.prune_before_s;
        }
        ++s.submitted;
    }
    shared_->work.notify_one();
}

ZoneStoreCounters ZoneStore::counters() const {
    std::lock_guard<std::mutex> lock(shared_->mutex);
    ZoneStoreCounters c = shared_->counters;
    if (shared_->busy)
        c.busy_s = std::chrono::duration<double>(Steady::now() - shared_->busy_since).count();
    return c;
}

bool ZoneStore::drain(std::chrono::milliseconds wait) {
    std::unique_lock<std::mutex> lock(shared_->mutex);
    return shared_->done.wait_for(
        lock, wait, [&] { return shared_->finished == shared_->submitted && !shared_->busy; });
}

}  // namespace persontrack::daemon
