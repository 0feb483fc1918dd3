// persontrackd with a site pose and zones, as a real process replaying a simulated walk in a
// loop: tracks in the site frame, ZONE and COUNTS lines, totals that survive a SIGKILL (at most
// the last interval lost), and a history `persontrack counts` sums to the same totals.
#include <catch2/catch.hpp>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "daemon/line_client.h"
#include "daemon/loopback_daemon.h"
#include "daemon/process.h"
#include "persontrack/sim/scenario.h"
#include "persontrack/sim/simulator.h"
#include "support/paths.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The demo walk (room frame: sensor at (0.6, 3.5), 1.3 m up), 40 frames: the walker is first
// seen near (4.6, 5), crosses y=3.8 going south and enters the area south of y=3.
struct Scene {
    std::string pcap, meta, zones;
};

const Scene& scene() {
    static Scene s;
    if (!s.pcap.empty()) return s;
    const auto dir = pt_test::scratch_dir("zones-daemon");
    s = {(dir / "walk.pcap").string(), (dir / "walk.json").string(), (dir / "zones.yaml").string()};
    auto scenario = persontrack::sim::load_scenario(
        (pt_test::source_dir() / "tools" / "scenarios" / "demo-512x10.yaml").string());
    persontrack::sim::Simulator sim(scenario, 1);
    persontrack::sim::write_simulation(sim, s.pcap, "", s.meta, 40);
    std::ofstream(s.zones)
        << "zones:\n"
           "  - {name: aisle, kind: line, line: [[3, 3.8], [8, 3.8]]}\n"
           "  - {name: south, kind: count, polygon: [[4, 0.5], [9, 0.5], [9, 3], "
           "[4, 3]]}\n";
    return s;
}

struct Totals {
    int64_t aisle_out = 0, south_entries = 0;
};

Totals totals_of_counts(const json& counts) {
    Totals t;
    for (const auto& z : counts["zones"]) {
        if (z["zone"] == "aisle") t.aisle_out = z["out_total"];
        if (z["zone"] == "south") t.south_entries = z["entries_total"];
    }
    return t;
}

Totals totals_of_file(const std::string& path) {
    std::ifstream in(path);
    const json j = json::parse(in);
    Totals t;
    for (const auto& z : j["zones"]) {
        if (z["zone"] == "aisle") t.aisle_out = z["exits"];
        if (z["zone"] == "south") t.south_entries = z["entries"];
    }
    return t;
}

std::vector<std::string> args(const Scene& s, const fs::path& dir) {
    return pt_test::loopback_daemon_args(
        s.meta, {"--replay", s.pcap, "--loop", "--rate", "2", "--set", "zones.file=" + s.zones,
                 "--set", "zones.state_file=" + (dir / "zone-totals.json").string(), "--set",
                 "zones.history_db=" + (dir / "history.sqlite").string(), "--set",
                 "output.counts_interval_s=0.5", "--set", "site.x=0.6", "--set", "site.y=3.5",
                 "--set", "site.z=1.3"});
}

// Lines of a running daemon until `done(counts line)` or timeout; ZONE and TRACKS lines kept.
struct Reader {
    std::vector<json> zone_events, tracks;
    json last_counts;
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
    const Scene& s = scene();
    const fs::path dir = pt_test::scratch_dir("zones-daemon-run");
    fs::remove(dir / "zone-totals.json");
    fs::remove(dir / "history.sqlite");

    pt_test::Child first(args(s, dir), (dir / "first.log").string());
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
    REQUIRE(r1.until(
        c1, [](const json& j) { return totals_of_counts(j).aisle_out >= 2; }, 60));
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
    first.signal(SIGKILL);
    CHECK(first.wait(5) == 128 + SIGKILL);

    // Saved before each COUNTS line went out: at most the interval after it was lost.
    const Totals saved = totals_of_file((dir / "zone-totals.json").string());
    CHECK(saved.aisle_out >= seen.aisle_out);
    CHECK(saved.south_entries >= seen.south_entries);
    CHECK(saved.aisle_out <= seen.aisle_out + 1);

    pt_test::Child second(args(s, dir), (dir / "second.log").string());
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
