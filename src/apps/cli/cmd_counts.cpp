// `persontrack counts`: the daemon's zone counts history (zones.history_db) per zone and time
// bucket, as a table, CSV or JSON.
#include <cmath>
#include <ctime>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.h"
#include "input_error.h"
#include "persontrack/exit_codes.h"
#include "persontrack/output/track_json.h"
#include "persontrack/zones/history.h"

namespace persontrack::cli {
namespace {

enum class Format { Table, Csv, Json };

struct CountsOptions {
    std::string db, zone, from, to, every = "1h";
    Format format = Format::Table;
};

// "15m", "1h", "1d", "30s" -> seconds; 0 when not understood.
double duration_s(const std::string& text) {
    size_t used = 0;
    double v = 0;
    try {
        v = std::stod(text, &used);
    } catch (const std::exception&) {
        return 0;
    }
    const std::string unit = text.substr(used);
    const double scale = unit == "s"   ? 1
                         : unit == "m" ? 60
                         : unit == "h" ? 3600
                         : unit == "d" ? 86400
                                       : 0;
    return v > 0 && std::isfinite(v) ? v * scale : 0;
}

// UTC "2026-12-15", "2026-12-15T08:00", "2026-12-15T08:00:00Z" or Unix seconds; NaN if neither.
double time_s(const std::string& text) {
    for (const char* f : {"%Y-%m-%dT%H:%M:%S", "%Y-%m-%dT%H:%M", "%Y-%m-%d %H:%M", "%Y-%m-%d"}) {
        std::tm tm{};
        std::istringstream in(text);
        in >> std::get_time(&tm, f);
        if (in.fail()) continue;
        std::string rest;
        std::getline(in, rest);
        if (rest.empty() || rest == "Z") return double(timegm(&tm));
    }
    size_t used = 0;
    try {
        const double v = std::stod(text, &used);
        if (used == text.size()) return v;
    } catch (const std::exception&) {
    }
    return NAN;
}

std::string iso(double s) { return output::iso_time(uint64_t(std::llround(s * 1e3)) * 1000000ull); }

double dwell_mean(const zones::HistoryRow& r) { return r.visits ? r.dwell_sum_s / r.visits : 0; }

void print_table(const std::vector<zones::HistoryRow>& rows) {
    std::cout << std::left << std::setw(26) << "start" << std::setw(16) << "zone" << std::setw(7)
              << "kind" << std::right << std::setw(9) << "in" << std::setw(9) << "out"
              << std::setw(11) << "occupancy" << std::setw(10) << "dwell_s"
              << "\n";
    for (const auto& r : rows)
        std::cout << std::left << std::setw(26) << iso(r.start_s) << std::setw(16) << r.zone
                  << std::setw(7) << r.kind << std::right << std::setw(9) << r.entries
                  << std::setw(9) << r.exits << std::setw(11) << r.occupancy << std::setw(10)
                  << std::fixed << std::setprecision(1) << dwell_mean(r) << "\n";
}

void print_csv(const std::vector<zones::HistoryRow>& rows) {
    std::cout << "start,end,zone,kind,entries,exits,occupancy_max,visits,dwell_mean_s\n";
    for (const auto& r : rows)
        std::cout << iso(r.start_s) << "," << iso(r.end_s) << "," << r.zone << "," << r.kind << ","
                  << r.entries << "," << r.exits << "," << r.occupancy << "," << r.visits << ","
                  << std::fixed << std::setprecision(3) << dwell_mean(r) << "\n";
}

void print_json(const std::vector<zones::HistoryRow>& rows) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const auto& r : rows)
        list.push_back({{"start", iso(r.start_s)},
                        {"end", iso(r.end_s)},
                        {"zone", r.zone},
                        {"kind", r.kind},
                        {"entries", r.entries},
                        {"exits", r.exits},
                        {"occupancy_max", r.occupancy},
                        {"visits", r.visits},
                        {"dwell_mean_s", std::round(dwell_mean(r) * 1000) / 1000}});
    std::cout << list.dump() << "\n";
}

zones::HistoryQuery query_of(const CountsOptions& o) {
    zones::HistoryQuery q;
    q.zone = o.zone;
    q.every_s = duration_s(o.every);
    if (q.every_s <= 0)
        throw CliError(Problem::BadArgument, "--every " + o.every,
                       "expected 15m, 1h, 1d (s, m, h, d)");
    if (!o.from.empty()) q.from_s = time_s(o.from);
    if (!o.to.empty()) q.to_s = time_s(o.to);
    if (std::isnan(q.from_s) || std::isnan(q.to_s))
        throw CliError(Problem::BadArgument,
                       std::isnan(q.from_s) ? "--from " + o.from : "--to " + o.to,
                       "expected a UTC time like 2026-12-15 or 2026-12-15T08:00, or Unix seconds");
    return q;
}

int run_counts(const CountsOptions& o) {
    try {
        const zones::HistoryQuery q = query_of(o);
        require_file(o.db);
        std::vector<zones::HistoryRow> rows;
        try {
            rows = zones::HistoryDb(o.db, true).query(q);
        } catch (const zones::HistoryError& e) {
            throw CliError(Problem::BadInput, o.db, e.what());
        }
        if (o.format == Format::Csv)
            print_csv(rows);
        else if (o.format == Format::Json)
            print_json(rows);
        else
            print_table(rows);
        return kExitOk;
    } catch (const std::exception&) {
        return report_current("counts", std::current_exception(), o.db);
    }
}

}  // namespace

void add_counts(CLI::App& app, int& exit_code) {
    auto o = std::make_shared<CountsOptions>();
    auto* cmd = app.add_subcommand(
        "counts",
        "Zone counts from persontrackd's history (zones.history_db): entries and exits (lines: "
        "in and out), largest occupancy and mean dwell per zone and time bucket, UTC");
    cmd->add_option("--db", o->db, "The history database (zone-history.sqlite)")->required();
    cmd->add_option("--zone", o->zone, "Only this zone");
    cmd->add_option("--from", o->from, "From this UTC time (2026-12-15, 2026-12-15T08:00)");
    cmd->add_option("--to", o->to, "Up to (not including) this UTC time");
    cmd->add_option("--every", o->every, "Bucket width: 15m, 1h, 1d (any N s/m/h/d)")
        ->default_val("1h");
    const std::map<std::string, Format> formats{
        {"table", Format::Table}, {"csv", Format::Csv}, {"json", Format::Json}};
    cmd->add_option("--format", o->format, "table, csv or json")
        ->transform(CLI::CheckedTransformer(formats, CLI::ignore_case))
        ->default_str("table");
    cmd->callback([o, &exit_code] { exit_code = run_counts(*o); });
}

}  // namespace persontrack::cli
