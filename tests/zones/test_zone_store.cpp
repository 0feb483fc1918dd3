// The zone totals' state file (atomic, restored by name and kind, a foreign file refused) and
// the SQLite counts history (rows appended, pruned, summed per bucket).
#include <sys/stat.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "persontrack/zones/engine.h"
#include "persontrack/zones/history.h"
#include "persontrack/zones/state_file.h"
#include "support/paths.h"

namespace pz = persontrack::zones;
namespace fs = std::filesystem;

namespace {

pz::ZoneSet two_zones() {
    return pz::parse_zones(
        "zones:\n  - {name: lobby, kind: count, polygon: [[0,0],[4,0],[4,3]]}\n"
        "  - {name: door, kind: line, line: [[6,-1],[6,4]]}\n",
        "z.yaml");
}

}  // namespace

TEST_CASE("zone state file: totals saved atomically and continued by name", "[zones]") {
    const fs::path dir = pt_test::scratch_dir("zone-state");
    const std::string path = (dir / "zone-totals.json").string();
    fs::remove(path);
    pz::ZoneSet set = two_zones();
    pz::ZoneState s = pz::make_state(set);
    CHECK(pz::restore_totals(path, set, s) == 0);  // no file yet: from zero
    s.total[0] = {12, 9, 9, 81.5};
    s.total[1] = {4, 7, 0, 0};
    pz::save_totals(path, set, s, 1765800000000000000ull);
    CHECK_FALSE(fs::exists(path + ".tmp"));

    // A new zone set: the door moved (same name, kind: continued), the lobby is gone, a new one.
    pz::ZoneSet moved = pz::parse_zones(
        "zones:\n  - {name: door, kind: line, line: [[7,-1],[7,4]]}\n"
        "  - {name: cafe, kind: count, polygon: [[0,0],[1,0],[1,1]]}\n",
        "z2.yaml");
    pz::ZoneState r = pz::make_state(moved);
    CHECK(pz::restore_totals(path, moved, r) == 1);
    CHECK(r.total[0].entries == 4);
    CHECK(r.total[0].exits == 7);
    CHECK(r.total[1].entries == 0);
    pz::ZoneState again = pz::make_state(set);
    CHECK(pz::restore_totals(path, set, again) == 2);
    CHECK(again.total[0].dwell_sum_s == Approx(81.5));
    CHECK(again.interval[0].entries == 0);  // an interval is never carried over

    std::ofstream(path) << "{\"zones\": 3}";
    pz::ZoneState bad = pz::make_state(set);
    CHECK_THROWS_AS(pz::restore_totals(path, set, bad), pz::StateFileError);
    std::ofstream(path)
        << "{\"format\":\"persontrack-zone-totals\",\"zones\":[{\"zone\":\"lobby\"}]}";
    CHECK_THROWS_AS(pz::restore_totals(path, set, bad), pz::StateFileError);
    CHECK(bad.total[0].entries == 0);
    CHECK_THROWS_AS(pz::save_totals((dir / "no-such-dir" / "x.json").string(), set, s, 0),
                    pz::StateFileError);
}

// The file records who was inside (the occupancy) for the record; a restore continues the
// totals only: the restarted daemon's tracks have new ids, so its occupancy starts from them.
// A state path that is a FIFO is refused at once instead of blocking the start on its open().
TEST_CASE("zone state file: occupancy recorded, not restored, a FIFO refused", "[zones]") {
    const fs::path dir = pt_test::scratch_dir("zone-state-occupancy");
    const std::string path = (dir / "zone-totals.json").string();
    fs::remove(path);
    pz::ZoneSet set = two_zones();
    pz::ZoneState s = pz::make_state(set);
    pz::update(set, s, 0.0, {{7, 2.5, 0.5, 1.0, true}, {8, 3.0, 0.5, 1.0, true}});
    REQUIRE(pz::occupancy(s, 0) == 2);  // both born inside the lobby
    s.total[0] = {5, 3, 3, 30};
    pz::save_totals(path, set, s, 1765800000000000000ull);

    pz::ZoneState r = pz::make_state(set);
    std::vector<int64_t> at_save;
    CHECK(pz::restore_totals(path, set, r, &at_save) == 2);
    REQUIRE(at_save.size() == 2);
    CHECK(at_save[0] == 2);
    CHECK(r.total[0].entries == 5);
    CHECK(pz::occupancy(r, 0) == 0);  // from the tracks this run sees

    const std::string fifo = (dir / "fifo.json").string();
    fs::remove(fifo);
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    pz::ZoneState f = pz::make_state(set);
    CHECK_THROWS_WITH(pz::restore_totals(fifo, set, f), Catch::Contains("not a regular file"));
}

TEST_CASE("zone history: rows per interval, summed per bucket, pruned by age", "[zones]") {
    const fs::path dir = pt_test::scratch_dir("zone-history");
    const std::string path = (dir / "h.sqlite").string();
    fs::remove(path);
    {
        pz::HistoryDb db(path);
        std::vector<pz::HistoryRow> rows;
        // 15-min intervals over two hours from 10:00 UTC (1765792800 = 2025-12-15T10:00:00Z).
        for (int i = 0; i < 8; ++i) {
            const double t0 = 1765792800.0 + 900 * i;
            rows.push_back({t0, t0 + 900, "lobby", "count", i, 1, i % 3, 1, 30.0});
            rows.push_back({t0, t0 + 900, "door", "line", 2, 0, 0, 0, 0});
        }
        db.append(rows);
    }
    pz::HistoryDb db(path, true);
    pz::HistoryQuery q;
    q.every_s = 3600;
    q.zone = "lobby";
    const auto hours = db.query(q);
    REQUIRE(hours.size() == 2);
    CHECK(hours[0].start_s == Approx(1765792800.0));
    CHECK(hours[0].entries == 0 + 1 + 2 + 3);
    CHECK(hours[1].entries == 4 + 5 + 6 + 7);
    CHECK(hours[0].exits == 4);
    CHECK(hours[0].occupancy == 2);  // the largest in the hour
    CHECK(hours[0].dwell_sum_s == Approx(120));
    q.zone = "";
    q.from_s = 1765792800.0 + 3600;
    CHECK(db.query(q).size() == 2);  // the second hour, both zones
    {
        pz::HistoryDb rw(path);
        rw.prune(1765792800.0 + 3600);  // rows that ended before 11:00 go
    }
    q.from_s = 0;
    q.zone = "lobby";
    const auto kept = db.query(q);
    REQUIRE(kept.size() == 2);
    CHECK(kept[0].entries == 3);  // only 10:45-11:00 is left of the first hour
    CHECK_THROWS_AS(pz::HistoryDb((dir / "missing.sqlite").string(), true), pz::HistoryError);
}
