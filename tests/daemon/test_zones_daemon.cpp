// persontrackd with a site pose and zones, as a real process replaying a simulated walk in a
// loop: tracks in the site frame, ZONE and COUNTS lines, totals that survive a SIGKILL (at most
// the last interval lost), and a history `persontrack counts` sums to the same totals.
#include <sys/stat.h>

#include <catch2/catch.hpp>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "daemon/line_client.h"
#include "daemon/loopback_daemon.h"
#include "daemon/process.h"
#include "support/paths.h"
#include "support/zones_walk.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Totals {
    int64_t aisle_out = 0, south_entries = 0, south_occupancy = 0;
    bool operator==(const Totals& o) const {
        return aisle_out == o.aisle_out && south_entries == o.south_entries &&
               south_occupancy == o.south_occupancy;
    }
};

Totals totals_of_counts(const json& counts) {
    Totals t;
    for (const auto& z : counts["zones"]) {
        if (z["zone"] == "aisle") t.aisle_out = z["out_total"];
        if (z["zone"] == "south") {
            t.south_entries = z["entries_total"];
            t.south_occupancy = z["occupancy"];
        }
    }
    return t;
}

Totals totals_of_file(const std::string& path) {
    std::ifstream in(path);
    const json j = json::parse(in);
    Totals t;
    for (const auto& z : j["zones"]) {
        if (z["zone"] == "aisle") t.aisle_out = z["exits"];
        if (z["zone"] == "south") {
            t.south_entries = z["entries"];
            t.south_occupancy = z["occupancy"];
        }
    }
    return t;
}

std::vector<std::string> args_with(const std::string& state_file, const std::string& history_db) {
    return pt_test::zones_walk_args({"--rate", "2", "--set", "zones.state_file=" + state_file,
                                     "--set", "zones.history_db=" + history_db, "--set",
                                     "output.counts_interval_s=0.5"});
}

std::vector<std::string> args(const fs::path& dir) {
    return args_with((dir / "zone-totals.json").string(), (dir / "history.sqlite").string());
}

// What a daemon's stream shows while its zone store's disk is stuck or failing.
struct DiskWatch {
    int counts = 0;                // COUNTS lines
    int tracks_after_trouble = 0;  // TRACKS lines with tracks after STATUS showed the trouble
    json status;                   // the newest STATUS
};

// Reads until `trouble(STATUS)` held and then 3 more COUNTS lines and 5 TRACKS with tracks came.
template <class Trouble>
DiskWatch watch_disk(pt_test::LineClient& c, Trouble trouble, double timeout_s) {
    DiskWatch w;
    bool seen = false;
    int counts_after = 0;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    std::string line;
    while (std::chrono::steady_clock::now() < end && c.read_line(line)) {
        const json j = json::parse(line);
        if (j["class"] == "STATUS") {
            w.status = j;
            seen = seen || trouble(j);
        }
        if (j["class"] == "COUNTS") {
            ++w.counts;
            counts_after += seen;
        }
        if (j["class"] == "TRACKS" && !j["tracks"].empty() && seen) ++w.tracks_after_trouble;
        if (counts_after >= 3 && w.tracks_after_trouble >= 5) break;
    }
    return w;
}

// Lines of a running daemon until `done(counts line)` or timeout; ZONE and TRACKS lines kept.
struct Reader {
    std::vector<json> zone_events, tracks;
    json last_counts, previous_counts;
    template <class Done>
    bool until(pt_test::LineClient& c, Done done, double timeout_s) {
        const auto end =
            std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
        std::string line;
        while (std::chrono::steady_clock::now() < end && c.read_line(line)) {
            const json j = json::parse(line);
            if (j["class"] == "ZONE") zone_events.push_back(j);
            if (j["class"] == "TRACKS" && !j["tracks"].empty()) tracks.push_back(j);
            if (j["class"] == "COUNTS") {
                previous_counts = last_counts;
                last_counts = j;
                if (done(j)) return true;
            }
        }
        return false;
    }
};

}  // namespace

TEST_CASE("persontrackd zones: site frame, events, counts kept across SIGKILL, history",
          "[daemon][zones]") {
    const fs::path dir = pt_test::scratch_dir("zones-daemon-run");
    fs::remove(dir / "zone-totals.json");
    fs::remove(dir / "history.sqlite");

    pt_test::Child first(args(dir), (dir / "first.log").string());
    const int port = first.wait_log_int(R"(track stream on tcp \S+ \(port (\d+)\))", 20);
    REQUIRE(port > 0);
    pt_test::LineClient c1(static_cast<uint16_t>(port));
    REQUIRE(c1.connected());
    std::string line;
    REQUIRE(c1.read_line(line));
    const json version = json::parse(line);
    CHECK(version["frame"] == "site");
    CHECK(version["site"]["x"] == 0.6);

    Reader r1;
    // Killed while the walker is inside the south area: the file then says occupancy 1.
    REQUIRE(r1.until(
        c1,
        [](const json& j) {
            const Totals t = totals_of_counts(j);
            return t.aisle_out >= 2 && t.south_occupancy == 1;
        },
        60));
    // Every walk of the loop crossed the aisle southwards once and entered the south area.
    bool out = false, enter = false;
    for (const auto& e : r1.zone_events) {
        const bool north = e["zone"] == "aisle" && e["event"] == "in" && e["how"] == "crossed";
        CHECK_FALSE(north);  // nobody walks north across it
        out = out || (e["zone"] == "aisle" && e["event"] == "out" && e["how"] == "crossed");
        enter = enter || (e["zone"] == "south" && e["event"] == "enter" && e["how"] == "crossed");
    }
    CHECK(out);
    CHECK(enter);
    // Positions in the room's frame: the sensor's (0.6, 3.5, 1.3) added.
    REQUIRE_FALSE(r1.tracks.empty());
    for (const auto& t : r1.tracks) {
        CHECK(t["tracks"][0]["x"].get<double>() > 3.5);
        CHECK(t["tracks"][0]["y"].get<double>() > 1.0);
        CHECK(t["tracks"][0]["z"].get<double>() > 0.4);  // the body's centre above the floor
    }
    const Totals seen = totals_of_counts(r1.last_counts);
    const Totals before = totals_of_counts(r1.previous_counts);
    first.signal(SIGKILL);
    CHECK(first.wait(5) == 128 + SIGKILL);

    // Saved by the zone store's thread just after each COUNTS line went out: the file holds the
    // totals and occupancy of the last line, or of the one before when the kill came between
    // the line and its write (at most the last interval and the one being written are lost).
    const Totals saved = totals_of_file((dir / "zone-totals.json").string());
    CHECK((saved == seen || saved == before));

    pt_test::Child second(args(dir), (dir / "second.log").string());
    const int port2 = second.wait_log_int(R"(track stream on tcp \S+ \(port (\d+)\))", 20);
    REQUIRE(port2 > 0);
    CHECK(second.wait_log("zone totals of 2 zones continued from", 5));
    pt_test::LineClient c2(static_cast<uint16_t>(port2));
    Reader r2;
    REQUIRE(r2.until(
        c2, [](const json&) { return true; }, 10));
    json first_counts = r2.last_counts;
    for (const auto& z : first_counts["zones"])
        if (z["zone"] == "aisle")
            CHECK(z["out_total"] == saved.aisle_out + z["out"].get<int64_t>());
    // Occupancy is not taken from the file (the tracks have new ids): it is the tracks this
    // daemon saw enter (crossed or born inside) and not leave, whatever the file said.
    int64_t inside = 0;
    for (const auto& e : r2.zone_events)
        if (e["zone"] == "south") inside += e["event"] == "enter" ? 1 : -1;
    CHECK(totals_of_counts(first_counts).south_occupancy == inside);
    CHECK(second.wait_log("occupancy restarts from the tracks seen", 1));
    REQUIRE(r2.until(
        c2, [&](const json& j) { return totals_of_counts(j).aisle_out >= saved.aisle_out + 1; },
        30));
    second.signal(SIGTERM);
    CHECK(second.wait(10) == 0);
    const Totals final_totals = totals_of_file((dir / "zone-totals.json").string());
    CHECK(final_totals.aisle_out >= saved.aisle_out + 1);

    // The history holds every interval both runs counted: its sum is the final total.
    const std::string out_json = (dir / "counts.json").string();
    REQUIRE(
        pt_test::run_child({pt_test::persontrack_bin(), "counts", "--db",
                            (dir / "history.sqlite").string(), "--every", "1d", "--format", "json"},
                           out_json, 20) == 0);
    std::ifstream in(out_json);
    const json rows = json::parse(in);
    int64_t aisle = 0, south = 0;
    for (const auto& row : rows) {
        if (row["zone"] == "aisle") aisle += row["exits"].get<int64_t>();
        if (row["zone"] == "south") south += row["entries"].get<int64_t>();
    }
    CHECK(aisle == final_totals.aisle_out);
    CHECK(south == final_totals.south_entries);
}

// The state file and history are written by the zone store's own thread: a disk that hangs (the
// totals' PATH.tmp is a FIFO nobody reads, so its open() blocks as on a dead NFS mount; the
// state file itself a FIFO too, which the restore must not block on) or one that fails (paths
// under a regular file) never stops the worker: TRACKS and COUNTS lines go on, STATUS shows the
// stuck write or counts the failures, the errors are logged rate-limited, and SIGTERM still
// stops the daemon (it gives a stuck write 5 s).
TEST_CASE("persontrackd zones: a stuck or failing state disk never stops the tracks",
          "[daemon][zones]") {
    const fs::path dir = pt_test::scratch_dir("zones-daemon-disk");
    fs::remove_all(dir / "state");
    fs::create_directories(dir / "state");
    const std::string state = (dir / "state" / "zone-totals.json").string();
    REQUIRE(::mkfifo(state.c_str(), 0600) == 0);
    REQUIRE(::mkfifo((state + ".tmp").c_str(), 0600) == 0);
    std::ofstream(dir / "a-file") << "not a directory\n";
    const std::string broken = (dir / "a-file" / "history.sqlite").string();

    SECTION("a write that hangs") {
        pt_test::Child d(args_with(state, (dir / "state" / "history.sqlite").string()),
                         (dir / "stuck.log").string());
        const int port = d.wait_log_int(R"(track stream on tcp \S+ \(port (\d+)\))", 20);
        REQUIRE(port > 0);
        CHECK(d.wait_log("not a regular file; counting from zero", 5));
        pt_test::LineClient c(static_cast<uint16_t>(port));
        REQUIRE(c.connected());
        const DiskWatch w = watch_disk(
            c, [](const json& st) { return st["zone_store"]["busy_s"].get<double>() >= 1.0; }, 90);
        CHECK(w.tracks_after_trouble >= 5);  // tracking went on while the write hung
        CHECK(w.status["zone_store"]["saves"] == 0);
        CHECK(w.status["zone_store"]["superseded"].get<int>() >= 2);  // newest totals kept
        d.signal(SIGTERM);
        CHECK(d.wait(30) == 0);
        CHECK(d.wait_log("zone store: a write of the zone totals or history has not finished", 1));
    }
    SECTION("writes that fail") {
        pt_test::Child d(args_with((dir / "a-file" / "zone-totals.json").string(), broken),
                         (dir / "failing.log").string());
        const int port = d.wait_log_int(R"(track stream on tcp \S+ \(port (\d+)\))", 20);
        REQUIRE(port > 0);
        pt_test::LineClient c(static_cast<uint16_t>(port));
        REQUIRE(c.connected());
        const DiskWatch w = watch_disk(
            c,
            [](const json& st) {
                return st["zone_store"]["save_errors"].get<int>() >= 2 &&
                       st["zone_store"]["history_errors"].get<int>() >= 2;
            },
            90);
        CHECK(w.tracks_after_trouble >= 5);
        CHECK(w.status["zone_store"]["saves"] == 0);
        d.signal(SIGTERM);
        CHECK(d.wait(30) == 0);
        // One COUNTS line every 0.5 s, one error each: the log has far fewer lines.
        std::ifstream log(dir / "failing.log");
        int state_errors = 0;
        for (std::string l; std::getline(log, l);)
            state_errors +=
                l.find("a-file/zone-totals.json.tmp: cannot create") != std::string::npos;
        CHECK(state_errors >= 1);
        CHECK(state_errors < w.counts);
    }
}
