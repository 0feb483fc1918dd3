// Scenario files: every shipped one loads; mistakes give one line naming file, line and field.
#include <catch2/catch.hpp>
#include <filesystem>

#include "persontrack/sim/motion.h"
#include "persontrack/sim/simulator.h"
#include "sim_support.h"

using namespace persontrack;

namespace {

std::string error_of(const std::string& yaml) {
    try {
        sim::Simulator s(sim::parse_scenario(yaml, "t.yaml"), 1);
    } catch (const sim::ScenarioError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("every scenario in tools/scenarios loads and lasts 20-60 s", "[sim][scenario-file]") {
    int n = 0;
    for (const auto& e :
         std::filesystem::directory_iterator(pt_test::source_dir() / "tools" / "scenarios")) {
        if (e.path().extension() != ".yaml") continue;
        INFO(e.path().string());
        const auto sc = sim::load_scenario(e.path().string());
        CHECK(sc.duration >= 20);
        CHECK(sc.duration <= 60);
        CHECK(sc.room.size[0] == 12);
        CHECK(sc.sensor.height == 1.3);
        CHECK_NOTHROW(sim::build_timeline(sc));
        ++n;
    }
    CHECK(n >= 11);
}

TEST_CASE("scenario mistakes are reported with file:line:col: field", "[sim][scenario-file]") {
    CHECK(error_of("duration: 5\nsenor: {}\n") == "t.yaml:2:1: senor: unknown key");
    CHECK(error_of("duration: 5\nsensor: {lidar_mode: 4096x10}\n").find("lidar_mode") !=
          std::string::npos);
    CHECK(error_of("duration: 5\nsensor: {profile: RNG15}\n").find("t.yaml:2:19: sensor.profile") ==
          0);
    CHECK(error_of("duration: abc\n") == "t.yaml:1:11: duration: expected a number, got 'abc'");
    CHECK(error_of("duration: 5\nobjects:\n  - {at: [1, 1], size: [1, 1], material: wood}\n")
              .find("t.yaml:3:24: object.size") == 0);
    CHECK(error_of("duration: 5\nobjects:\n  - {at: [1, 1], size: [1, 1, 1], material: gold}\n")
              .find("unknown material 'gold'") != std::string::npos);
    CHECK(error_of("duration: 5\npersons:\n  - id: 1\n    start: [3, 3]\n    script:\n"
                   "      - dance: 3\n")
              .find("t.yaml:6:9: script.dance: unknown action") == 0);
    CHECK(error_of("duration: 5\npersons:\n  - id: 1\n    start: [3, 3]\n    script:\n"
                   "      - place: box9\n")
              .find("t.yaml:6:9: script: unknown prop 'box9'") == 0);
    CHECK(error_of("duration: 5\nsensor: {position: [20, 3]}\n").find("inside the room") !=
          std::string::npos);
    CHECK(error_of("duration: 5\nsensor: {metadata: nowhere.json}\n").find("sensor.metadata") == 0);
    CHECK(error_of("duration: 5\n: : [\n").find("t.yaml:") == 0);
    CHECK(error_of("duration: 5\n") == "");
}

// Proves each section's key table reaches nested sections, script parameters and the list
// items, and that a box's and a cylinder's keys are not silently mixed.
TEST_CASE("scenario key tables: nested keys, action parameters, shapes", "[sim][scenario-file]") {
    CHECK(error_of("duration: 5\nsensor: {motion: {vibration: {amp: 1}}}\n") ==
          "t.yaml:2:31: sensor.motion.vibration.amp: unknown key");
    CHECK(error_of("duration: 5\nsensor: {motion: {turns: [{over: 1}]}}\n") ==
          "t.yaml:2:27: sensor.motion.turns.at: missing");
    CHECK(error_of("duration: 5\nroom: {doorways: [{wall: north, at: 1, depth: 1}]}\n") ==
          "t.yaml:2:40: room.doorways[].depth: unknown key");
    CHECK(error_of("duration: 5\nroom: {doorways: [{at: 1}]}\n").find("doorway.wall: missing") !=
          std::string::npos);
    CHECK(error_of("duration: 5\nmaterials: {foo: {shine: 2}}\n") ==
          "t.yaml:2:19: materials.foo.shine: unknown key");
    CHECK(error_of("duration: 5\npersons:\n  - id: 1\n    start: [3, 3]\n    script:\n"
                   "      - stand: 2\n        speed: 1\n") ==
          "t.yaml:7:9: script.stand.speed: unknown parameter");
    CHECK(error_of("duration: 5\npersons:\n  - id: 1\n    start: [3, 3]\n    script:\n"
                   "      - walk: [[4, 4]]\n        speed: -1\n") ==
          "t.yaml:7:16: script.walk.speed: must be > 0");
    CHECK(error_of("duration: 5\nobjects: [{at: [1, 1], type: cylinder, radius: 0.3, height: 2, "
                   "size: [1, 1, 1]}]\n")
              .find("object.size: for a box") != std::string::npos);
    CHECK(error_of("duration: 5\nobjects: [{at: [1, 1], size: [1, 1, 1], height: 2}]\n")
              .find("object.height: for a cylinder") != std::string::npos);
    CHECK(error_of("duration: 5\nobjects: {at: [1, 1]}\n") ==
          "t.yaml:2:10: objects: expected a list");
    CHECK(error_of("duration: 5\nobjects: [{at: [1, 1], type: cylinder, radius: 0.3, height: 2}]\n"
                   "persons: [{id: 1, start: [3, 3], script: [{walk: [[4, 4]], speed: 2}, "
                   "{stretch: up, duration: 2}, {jump: 2}, {sit: 3}]}]\n") == "");
}

TEST_CASE("a missing scenario file is an error naming it", "[sim][scenario-file]") {
    CHECK_THROWS_WITH(sim::load_scenario("/nonexistent/x.yaml"),
                      Catch::Contains("/nonexistent/x.yaml") && Catch::Contains("cannot be read"));
}
