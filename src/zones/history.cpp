// SQLite counts history (history.h).
#include "persontrack/zones/history.h"

#include <sqlite3.h>

#include <algorithm>

namespace persontrack::zones {
namespace {

// One prepared statement, finalized on every path out.
struct Statement {
    sqlite3_stmt* s = nullptr;
    Statement(sqlite3* db, const char* sql, const std::string& path) {
        if (sqlite3_prepare_v2(db, sql, -1, &s, nullptr) != SQLITE_OK)
            throw HistoryError(path + ": " + sqlite3_errmsg(db));
    }
    ~Statement() { sqlite3_finalize(s); }
};

constexpr const char* kSchema =
    "CREATE TABLE IF NOT EXISTS counts (start_s REAL NOT NULL, end_s REAL NOT NULL, "
    "zone TEXT NOT NULL, kind TEXT NOT NULL, entries INTEGER NOT NULL, exits INTEGER NOT NULL, "
    "occupancy INTEGER NOT NULL, visits INTEGER NOT NULL, dwell_sum_s REAL NOT NULL);"
    "CREATE INDEX IF NOT EXISTS counts_start ON counts(start_s);";

}  // namespace

HistoryDb::HistoryDb(const std::string& path, bool read_only) : path_(path) {
    const int flags = read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
    if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
        const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
        sqlite3_close(db_);
        db_ = nullptr;
        throw HistoryError(path + ": cannot open counts history: " + why);
    }
    sqlite3_busy_timeout(db_, 2000);  // a `persontrack counts` reading it meanwhile
    try {
        if (!read_only) {
            exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;");
            exec(kSchema);
        } else {
            Statement check(db_, "SELECT start_s FROM counts LIMIT 1", path_);
        }
    } catch (...) {
        sqlite3_close(db_);
        db_ = nullptr;
        throw;
    }
}

HistoryDb::~HistoryDb() { sqlite3_close(db_); }

void HistoryDb::exec(const char* sql) const {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
        const std::string why = err ? err : sqlite3_errmsg(db_);
        sqlite3_free(err);
        throw HistoryError(path_ + ": " + why);
    }
}

void HistoryDb::append(const std::vector<HistoryRow>& rows) {
    exec("BEGIN");
    try {
        Statement st(db_, "INSERT INTO counts VALUES (?,?,?,?,?,?,?,?,?)", path_);
        for (const auto& r : rows) {
            sqlite3_reset(st.s);
            sqlite3_bind_double(st.s, 1, r.start_s);
            sqlite3_bind_double(st.s, 2, r.end_s);
            sqlite3_bind_text(st.s, 3, r.zone.c_str(), -1, SQLITE_TRANSIENT);
            sqlite3_bind_text(st.s, 4, r.kind.c_str(), -1, SQLITE_TRANSIENT);
            sqlite3_bind_int64(st.s, 5, r.entries);
            sqlite3_bind_int64(st.s, 6, r.exits);
            sqlite3_bind_int64(st.s, 7, r.occupancy);
            sqlite3_bind_int64(st.s, 8, r.visits);
            sqlite3_bind_double(st.s, 9, r.dwell_sum_s);
            if (sqlite3_step(st.s) != SQLITE_DONE)
                throw HistoryError(path_ + ": " + sqlite3_errmsg(db_));
        }
    } catch (...) {
        sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
        throw;
    }
    exec("COMMIT");
}

void HistoryDb::prune(double older_than_s) {
    Statement st(db_, "DELETE FROM counts WHERE end_s < ?", path_);
    sqlite3_bind_double(st.s, 1, older_than_s);
    if (sqlite3_step(st.s) != SQLITE_DONE) throw HistoryError(path_ + ": " + sqlite3_errmsg(db_));
}

std::vector<HistoryRow> HistoryDb::query(const HistoryQuery& q) const {
    Statement st(db_,
                 "SELECT CAST(start_s / ?1 AS INTEGER) * ?1 AS b, zone, kind, SUM(entries), "
                 "SUM(exits), MAX(occupancy), SUM(visits), SUM(dwell_sum_s), MAX(end_s) "
                 "FROM counts WHERE start_s >= ?2 AND start_s < ?3 AND (?4 = '' OR zone = ?4) "
                 "GROUP BY b, zone, kind ORDER BY b, zone",
                 path_);
    sqlite3_bind_double(st.s, 1, q.every_s);
    sqlite3_bind_double(st.s, 2, q.from_s);
    sqlite3_bind_double(st.s, 3, q.to_s);
    sqlite3_bind_text(st.s, 4, q.zone.c_str(), -1, SQLITE_TRANSIENT);
    std::vector<HistoryRow> out;
    int rc;
    while ((rc = sqlite3_step(st.s)) == SQLITE_ROW) {
        HistoryRow r;
        r.start_s = sqlite3_column_double(st.s, 0);
        r.end_s = std::min(sqlite3_column_double(st.s, 8), r.start_s + q.every_s);
        r.zone = reinterpret_cast<const char*>(sqlite3_column_text(st.s, 1));
        r.kind = reinterpret_cast<const char*>(sqlite3_column_text(st.s, 2));
        r.entries = sqlite3_column_int64(st.s, 3);
        r.exits = sqlite3_column_int64(st.s, 4);
        r.occupancy = sqlite3_column_int64(st.s, 5);
        r.visits = sqlite3_column_int64(st.s, 6);
        r.dwell_sum_s = sqlite3_column_double(st.s, 7);
        out.push_back(std::move(r));
    }
    if (rc != SQLITE_DONE) throw HistoryError(path_ + ": " + sqlite3_errmsg(db_));
    return out;
}

}  // namespace persontrack::zones
