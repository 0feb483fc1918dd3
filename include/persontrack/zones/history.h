// The counts history: one row per zone and COUNTS interval in an SQLite database beside the
// state file, kept for zones.history_days; read by `persontrack counts`.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

struct sqlite3;

namespace persontrack::zones {

struct HistoryError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct HistoryRow {
    double start_s = 0, end_s = 0;  // Unix seconds (UTC) of the interval
    std::string zone, kind;
    int64_t entries = 0, exits = 0;  // lines: in, out
    int64_t occupancy = 0;           // at the end of the interval (max over a bucket)
    int64_t visits = 0;
    double dwell_sum_s = 0;
};

struct HistoryQuery {
    std::string zone;  // "" every zone
    double from_s = 0, to_s = 1e18;
    double every_s = 3600;  // bucket width
};

class HistoryDb {
public:
    // Creates the file and its table when missing; read_only opens an existing one. Throws.
    explicit HistoryDb(const std::string& path, bool read_only = false);
    ~HistoryDb();
    HistoryDb(const HistoryDb&) = delete;
    HistoryDb& operator=(const HistoryDb&) = delete;

    void append(const std::vector<HistoryRow>& rows);  // one transaction
    void prune(double older_than_s);                   // rows that ended before this
    // Rows summed per bucket (start_s = the bucket's start) and zone, in time order.
    std::vector<HistoryRow> query(const HistoryQuery& q) const;

private:
    void exec(const char* sql) const;
    std::string path_;
    sqlite3* db_ = nullptr;
};

}  // namespace persontrack::zones
