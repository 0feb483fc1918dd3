// Issue 20: persontrackd tells its clients that the sensor moved: one ERROR line, STATUS
// view_moving / view_moves, one log line, empty TRACKS while it moves, tracks again after.
#include <catch2/catch.hpp>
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

TEST_CASE("persontrackd: a bumped sensor gives one ERROR, STATUS view_moving, then tracks again",
          "[e2e][view_motion]") {
    // tests/scenarios/sensor-bumped.yaml with its 5-degree turn at 3 s, 8 s replayed through the
    // daemon with its IMU packets. The file sink gets every line.
    const auto dir = pt_test::scratch_dir("sensor-moved");
    const std::string pcap = (dir / "bumped.pcap").string(), meta = (dir / "bumped.json").string();
    const std::string out = (dir / "all.jsonl").string(), log = (dir / "daemon.log").string();
    std::filesystem::remove(out);
    auto sc = persontrack::sim::load_scenario(
        (pt_test::source_dir() / "tests" / "scenarios" / "sensor-bumped.yaml").string());
    sc.sensor.motion.turns.at(0).at = 3.0;  // sooner, for a shorter test
    persontrack::sim::Simulator sim(sc, 1);
    persontrack::sim::write_simulation(sim, pcap, "", meta, 80);
    // Real time, STATUS every 0.1 s: the STATUS saying "still" comes within about a scan of the
    // view settling, long before the rebuilt background confirms a person (5 + 3 scans).
    auto args = pt_test::loopback_daemon_args(
        meta, {"--replay", pcap, "--rate", "1", "--set", "output.status_interval_s=0.1", "--set",
               "output.file.path=" + out, "--set", "log.level=info"});
    pt_test::Child daemon(args, log, pt_test::sanitizer_child_env());
    REQUIRE(daemon.wait(60) == 0);  // exits after the replay

    int errors = 0, moving_status = 0, tracks_while_moving = 0, tracked_after = 0;
    bool moving = false, moved_once = false;
    json last_status;
    std::ifstream in(out);
    for (std::string line; std::getline(in, line);) {
        const json j = json::parse(line);
        if (j["class"] == "ERROR") {
            CHECK(j["message"].get<std::string>().rfind("sensor moved", 0) == 0);
            ++errors;
            moving = moved_once = true;
        } else if (j["class"] == "STATUS") {
            REQUIRE(j.contains("view_moving"));
            moving_status += j["view_moving"].get<bool>();
            if (moved_once && !j["view_moving"].get<bool>()) moving = false;
            last_status = j;
        } else if (j["class"] == "TRACKS") {
            if (moving) tracks_while_moving += !j["tracks"].empty();
            if (moved_once && !moving) tracked_after += !j["tracks"].empty();
        }
    }
    CHECK(errors == 1);
    CHECK(moving_status >= 1);
    CHECK(tracks_while_moving == 0);
    CHECK(tracked_after > 0);
    CHECK(last_status["view_moves"] == 1);
    CHECK(last_status["view_moving"] == false);
    std::ifstream lf(log);
    int log_lines = 0;
    for (std::string line; std::getline(lf, line);)
        log_lines += line.find("sensor moved") != std::string::npos;
    CHECK(log_lines == 1);
}
