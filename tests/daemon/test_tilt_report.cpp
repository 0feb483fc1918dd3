// Issue 14: persontrackd reports the mount's estimated tilt in VERSION and STATUS, from the IMU
// packets of a tilted sensor, and keeps the tracks in the sensor frame.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "daemon/loopback_daemon.h"
#include "daemon/process.h"
#include "persontrack/sim/scenario.h"
#include "persontrack/sim/simulator.h"
#include "support/paths.h"

using nlohmann::json;

TEST_CASE("persontrackd: VERSION and STATUS say the tilt the IMU measured", "[e2e][level]") {
    // tests/scenarios/tilt-office-roll10.yaml (pitched 8, rolled 10 degrees), 2 s replayed at full
    // speed with its IMU packets into the file sink. Before the first scan the VERSION line
    // knows no tilt; once the background is built a new VERSION and every STATUS carry it.
    const auto dir = pt_test::scratch_dir("tilt-report");
    const std::string pcap = (dir / "tilt.pcap").string(), meta = (dir / "tilt.json").string();
    const std::string out = (dir / "all.jsonl").string(), log = (dir / "daemon.log").string();
    std::filesystem::remove(out);
    auto sc = persontrack::sim::load_scenario(
        (pt_test::source_dir() / "tests" / "scenarios" / "tilt-office-roll10.yaml").string());
    persontrack::sim::Simulator sim(sc, 1);
    persontrack::sim::write_simulation(sim, pcap, "", meta, 20);
    auto args = pt_test::loopback_daemon_args(
        meta, {"--replay", pcap, "--rate", "1", "--set", "output.status_interval_s=0.2", "--set",
               "output.file.path=" + out});
    pt_test::Child daemon(args, log, pt_test::sanitizer_child_env());
    REQUIRE(daemon.wait(60) == 0);

    int versions = 0, statuses = 0;
    json last_version, last_status;
    std::ifstream in(out);
    for (std::string line; std::getline(in, line);) {
        const json j = json::parse(line);
        if (j["class"] == "VERSION") {
            if (versions++ == 0) CHECK(j["tilt_source"] == "none");
            CHECK(j["frame"] == "sensor");
            last_version = j;
        } else if (j["class"] == "STATUS") {
            ++statuses;
            last_status = j;
        }
    }
    REQUIRE(versions >= 2);
    REQUIRE(statuses >= 1);
    // 0.2 degrees: the estimate averages the last (up to 200) noisy accelerometer samples, which
    // under load may be fewer; a wrong axis, sign or frame is off by degrees.
    for (const json& j : {last_version, last_status}) {
        CHECK(j["tilt_source"] == "imu");
        CHECK(j["pitch_deg"].get<double>() == Approx(8.0).margin(0.2));
        CHECK(j["roll_deg"].get<double>() == Approx(10.0).margin(0.2));
        CHECK(j["levelled"] == true);
    }
}

namespace {

// The confirmed tracks (site frame) and the last VERSION of a persontrackd file sink.
struct SiteRun {
    std::vector<json> tracks;
    json version;
};

SiteRun site_run(const std::string& pcap, const std::string& meta, const std::filesystem::path& dir,
                 const std::string& name, const std::vector<std::string>& extra) {
    const std::string out = (dir / (name + ".jsonl")).string();
    std::filesystem::remove(out);
    std::vector<std::string> a = {"--replay", pcap,         "--rate", "2",
                                  "--set",    "site.x=0.6", "--set",  "site.y=3.5",
                                  "--set",    "site.z=2.8", "--set",  "output.file.path=" + out};
    a.insert(a.end(), extra.begin(), extra.end());
    pt_test::Child daemon(pt_test::loopback_daemon_args(meta, a), (dir / (name + ".log")).string(),
                          pt_test::sanitizer_child_env());
    REQUIRE(daemon.wait(120) == 0);
    SiteRun r;
    std::ifstream in(out);
    for (std::string line; std::getline(in, line);) {
        const json j = json::parse(line);
        if (j["class"] == "VERSION") r.version = j;
        if (j["class"] != "TRACKS") continue;
        for (const auto& t : j["tracks"])
            if (t["state"] != "coasting") r.tracks.push_back(t);
    }
    return r;
}

}  // namespace

TEST_CASE("persontrackd: a site without pitch and roll takes them from the IMU levelling",
          "[e2e][level][zones]") {
    // tests/scenarios/tilt-office-pitch20.yaml: the sensor 2.8 m up on the west wall at (0.6,
    // 3.5), pitched 20 degrees down; two people walk loops in x 3..10, y 2..5. The site gives
    // x, y, z only: the pitch comes from the IMU estimate, so every confirmed track lies in the
    // room on the floor plane (box centres 0.25-1.4 m up, 0.83 m on average). Unlevelled, a person 5 m away would be
    // 1.7 m off in height. With pipeline.level.level_frame_tracks as well (ignored with a site,
    // as docs/zones.md says) the tracks are the same. A given site.pitch_deg wins over the IMU.
    const auto dir = pt_test::scratch_dir("tilt-site");
    const std::string pcap = (dir / "p20.pcap").string(), meta = (dir / "p20.json").string();
    auto sc = persontrack::sim::load_scenario(
        (pt_test::source_dir() / "tests" / "scenarios" / "tilt-office-pitch20.yaml").string());
    persontrack::sim::Simulator sim(sc, 1);
    persontrack::sim::write_simulation(sim, pcap, "", meta, 80);

    // Every confirmed track in the room, its box centre at a person's mid-height.
    auto on_floor = [](const SiteRun& r) {
        REQUIRE(r.tracks.size() >= 20);
        double mean_z = 0;
        for (const auto& t : r.tracks) {
            mean_z += t["z"].get<double>() / double(r.tracks.size());
            CHECK(t["z"].get<double>() > 0.25);  // a body partly seen near the sensor: lower
            CHECK(t["z"].get<double>() < 1.4);
            CHECK(t["x"].get<double>() > 2.5);
            CHECK(t["x"].get<double>() < 10.6);
            CHECK(t["y"].get<double>() > 1.4);
            CHECK(t["y"].get<double>() < 5.6);
        }
        CHECK(mean_z == Approx(0.83).margin(0.15));  // half of a 1.62-1.78 m person
    };
    const SiteRun imu = site_run(pcap, meta, dir, "imu", {});
    CHECK(imu.version["frame"] == "site");
    CHECK(imu.version["site"]["tilt_from"] == "imu");
    CHECK(imu.version["site"]["pitch_deg"].get<double>() == Approx(20.0).margin(0.1));
    on_floor(imu);

    const SiteRun level =
        site_run(pcap, meta, dir, "level", {"--set", "pipeline.level.level_frame_tracks=true"});
    CHECK(level.version["frame"] == "site");
    on_floor(level);

    const SiteRun given = site_run(pcap, meta, dir, "given", {"--set", "site.pitch_deg=0"});
    CHECK(given.version["site"]["tilt_from"] == "site");
    CHECK(given.version["site"]["pitch_deg"] == 0.0);
    REQUIRE_FALSE(given.tracks.empty());
    double worst = 0;  // the unlevelled pose puts far tracks high above (or below) the floor
    for (const auto& t : given.tracks)
        worst = std::max(worst, std::fabs(t["z"].get<double>() - 0.85));
    CHECK(worst > 1.0);
}
