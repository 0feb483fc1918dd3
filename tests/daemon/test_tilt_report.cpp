// Issue 14: persontrackd reports the mount's estimated tilt in VERSION and STATUS, from the IMU
// packets of a tilted sensor, and keeps the tracks in the sensor frame.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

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
    for (const json& j : {last_version, last_status}) {
        CHECK(j["tilt_source"] == "imu");
        CHECK(j["pitch_deg"].get<double>() == Approx(8.0).margin(0.05));
        CHECK(j["roll_deg"].get<double>() == Approx(10.0).margin(0.05));
        CHECK(j["levelled"] == true);
    }
}
