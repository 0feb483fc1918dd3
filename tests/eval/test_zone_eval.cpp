// persontrack eval --zones: the zone engine on truth and on tracks, scored per zone and
// direction; on the bundled capture with its shipped zones file, and on made-up streams where
// the counts are known to be off.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "persontrack/eval/zone_score.h"
#include "support/paths.h"

namespace fs = std::filesystem;
namespace pe = persontrack::eval;

namespace {

int sh(const std::string& cmd) {
    const int status = std::system(
        (cmd + " 2>>" + (pt_test::scratch_dir("zone-eval") / "stderr.txt").string()).c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

pe::TruthFrame truth_at(uint32_t f, double x, double y) {
    pe::TruthFrame t;
    t.frame_id = f;
    t.sensor_time_ns = uint64_t(f) * 100000000ull;
    pe::TruthObject o;
    o.id = 1;
    o.x = x, o.y = y, o.z = -0.4;
    t.persons.push_back(o);
    return t;
}

pe::TrackFrame track_at(uint32_t f, int64_t id, double x, double y) {
    pe::TrackFrame t;
    t.frame_id = f;
    t.sensor_time_ns = uint64_t(f) * 100000000ull;
    t.tracks.push_back({id, "confirmed", x, y, -0.4});
    return t;
}

}  // namespace

TEST_CASE("eval --zones: the demo capture's walk crosses the aisle and enters the south desks",
          "[eval][zones]") {
    // The shipped zones file (tools/demo) on the bundled capture: the truth has exactly one
    // southward aisle crossing and one entry; the tracks count the same, within 1 s.
    const fs::path dir = pt_test::scratch_dir("zone-eval");
    const fs::path pcaps = pt_test::source_dir() / "pcaps";
    const std::string bin = pt_test::persontrack_bin();
    const auto tracks = dir / "demo.jsonl", report = dir / "demo-zones.json";
    REQUIRE(sh(bin + " replay " + (pcaps / "office-walk-512x10.pcap").string() +
               " --zero-latency -q --out " + tracks.string()) == 0);
    REQUIRE(sh(bin + " eval --truth " + (pcaps / "office-walk-512x10.truth.jsonl").string() +
               " --tracks " + tracks.string() + " --zones " +
               (pcaps / "office-walk-512x10.zones.yaml").string() +
               " --site 0.6,3.5,1.3 --json > " + report.string()) == 0);
    std::ifstream in(report);
    const auto j = nlohmann::json::parse(in)["zones"];
    std::map<std::string, nlohmann::json> by;
    for (const auto& d : j["directions"])
        by[d["zone"].get<std::string>() + "/" + d["event"].get<std::string>()] = d;
    CHECK(by["aisle/out"]["true"] == 1);
    CHECK(by["aisle/out"]["counted"] == 1);
    CHECK(by["aisle/out"]["matched"] == 1);
    CHECK(by["aisle/in"]["true"] == 0);
    CHECK(by["south-desks/enter"]["true"] == 1);
    CHECK(by["south-desks/enter"]["counted"] == 1);
    CHECK(j["counting_accuracy"] == 1.0);
    // Without the pose the zones lie elsewhere: nothing true to count there.
    REQUIRE(sh(bin + " eval --truth " + (pcaps / "office-walk-512x10.truth.jsonl").string() +
               " --tracks " + tracks.string() + " --zones " +
               (pcaps / "office-walk-512x10.zones.yaml").string() + " --site 0,0,0,90 --json > " +
               report.string()) == 0);
    std::ifstream in2(report);
    CHECK(nlohmann::json::parse(in2)["zones"]["directions"][0]["true"] == 0);
}

TEST_CASE("eval --zones: miscounts, late events and occupancy errors are scored", "[eval][zones]") {
    auto set = persontrack::zones::parse_zones(
        "zones:\n  - {name: gate, kind: line, line: [[2, 5], [2, -5]]}\n"
        "  - {name: east, kind: count, polygon: [[2, -5], [9, -5], [9, 5], [2, 5]]}\n",
        "z.yaml");
    std::vector<pe::TruthFrame> truth;
    std::vector<pe::TrackFrame> tracks;
    // The person walks east across x=2 at frame 20 (x = 0.1 * f); the track follows 1.5 s
    // late (15 frames) and is split in two ids mid-way, born again outside (x=1.4) at frame 40.
    for (uint32_t f = 0; f < 60; ++f) {
        truth.push_back(truth_at(f, 0.1 * f, 0));
        const double late = 0.1 * (double(f) - 15);
        tracks.push_back(
            track_at(f, f < 40 ? 1 : 2, f < 40 ? late : 0.1 * (double(f) - 41) + 1.5, 0));
    }
    const pe::ZoneMetrics m = pe::score_zones(set, truth, tracks, {});
    REQUIRE(m.directions.size() == 4);
    const auto& in = m.directions[0];  // gate/in
    CHECK(in.zone == "gate");
    CHECK(in.event == "in");  // west -> east is right to left on a southward line
    CHECK(in.truth == 1);
    CHECK(in.counted == 2);  // the new id crossed again
    CHECK(in.matched == 0);  // 1.5 s late: not within 1 s
    CHECK(in.accuracy() == 0.0);
    CHECK(m.directions[2].event == "enter");
    CHECK(m.directions[2].truth == 1);
    CHECK(m.directions[2].counted == 2);
    REQUIRE(m.occupancy.size() == 1);
    CHECK(m.occupancy[0].frames == 60);
    CHECK(m.occupancy[0].frames_off > 15);  // late in, lost at 40, late again
    CHECK(m.accuracy() < 0.5);
}

TEST_CASE("eval --zones: a crossing seen only while the track was tentative is counted",
          "[eval][zones]") {
    // tools/scenarios/doorways.yaml's person 3 walks west from x=10.5 at start-up; the tracker
    // sees them first at x=10.38 (tentative) and confirms them at x=10.19. A line at x=10.28
    // lies between: from the confirmed tracks alone the track has no side before the line and
    // the crossing is lost; with the tentative tracks (what persontrackd's zones get) it is one
    // `in`, within 1 s of the truth's, and the tracks themselves are the same.
    const fs::path dir = pt_test::scratch_dir("zone-eval");
    const std::string bin = pt_test::persontrack_bin();
    const std::string base = (dir / "early").string();
    REQUIRE(sh(bin + " sim " + (pt_test::source_dir() / "tools/scenarios/doorways.yaml").string() +
               " --frames 30 -q --out " + base + ".pcap --truth " + base + ".truth.jsonl" +
               " --meta-out " + base + ".json") == 0);
    REQUIRE(sh(bin + " replay " + base + ".pcap --zero-latency -q --out " + base + ".a.jsonl") ==
            0);
    REQUIRE(sh(bin + " replay " + base + ".pcap --zero-latency -q --out " + base +
               ".b.jsonl --set pipeline.report_tentative=true") == 0);
    std::ofstream(base + ".zones.yaml")
        << "hysteresis_m: 0.1\nzones:\n  - name: early\n"
           "    kind: line\n    line: [[10.28, 3.5], [10.28, 5.5]]\n";
    auto in_of = [&](const std::string& tracks) {
        const pe::ZoneMetrics m =
            pe::score_zones(persontrack::zones::load_zones(base + ".zones.yaml"),
                            pe::read_truth(base + ".truth.jsonl"), pe::read_tracks(tracks),
                            pe::ZoneScoreParams{1.0, {0.6, 3.5, 1.3, 0, 0, 0}, false});
        REQUIRE(m.directions.size() == 2);
        return m.directions[0];  // early/in
    };
    const pe::DirectionScore without = in_of(base + ".a.jsonl"), with = in_of(base + ".b.jsonl");
    CHECK(without.truth == 1);
    CHECK(without.counted == 0);
    CHECK(with.truth == 1);
    CHECK(with.counted == 1);
    CHECK(with.matched == 1);
    const auto a = pe::read_tracks(base + ".a.jsonl"), b = pe::read_tracks(base + ".b.jsonl");
    REQUIRE(a.size() == b.size());
    for (size_t i = 0; i < a.size(); ++i) {
        REQUIRE(a[i].tracks.size() == b[i].tracks.size());
        for (size_t k = 0; k < a[i].tracks.size(); ++k) CHECK(a[i].tracks[k].x == b[i].tracks[k].x);
    }
}
