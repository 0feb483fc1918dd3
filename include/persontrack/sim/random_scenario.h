// Random but reproducible scenarios (issue 14): `persontrack sim --random SEED` draws a place,
// a sensor, its mount, persons and movers in the scenario schema (tools/scenarios/README.md).
// The same seed gives the same Scenario, and scenario_yaml() the same bytes, on every platform:
// draws use sim::Rng (SplitMix64), never <random>'s distributions.
#pragma once

#include <cstdint>
#include <string>

#include "persontrack/sim/scenario.h"

namespace persontrack::sim {

// The documented ranges of every draw; tests check generated scenes against these.
namespace random_limits {
constexpr double kMinDuration = 20, kMaxDuration = 40;  // s
constexpr double kLongDuration = 60;                    // s, the scenes with a long stander
constexpr double kMaxRoomLength = 80, kMaxRoomWidth = 60;
constexpr double kMinMountHeight = 0.5, kMaxMountHeight = 4.0;  // m
constexpr double kMaxTiltDeg = 20;                              // pitch and roll, each
constexpr int kMinPersons = 1, kMaxPersons = 20;                // 0 in an "empty" scene
constexpr double kMinPersonHeight = 1.0, kMaxPersonHeight = 2.1;
constexpr double kChildHeight = 1.35;  // drawn persons below this are children
constexpr double kMinBuild = 0.6, kMaxBuild = 1.4;
constexpr double kMaxSpeed = 3.5, kRunSpeed = 2.2;  // m/s; running from kRunSpeed
constexpr double kMaxStand = 60;                    // s, standing still (also from start-up)
constexpr int kMinGroup = 2, kMaxGroup = 4;
constexpr double kMinGroupGap = 0.5, kMaxGroupGap = 0.8;  // m between neighbours' centres
}  // namespace random_limits

enum class PlaceKind { Office, Hall, Corridor, Lobby, ShopFloor, Warehouse };
const char* to_string(PlaceKind kind);

// Who the persons are: the usual mix, or (`sim --traffic doorways`) walk-ins through the
// doorways, most leaving again, for counting at doorways (docs/zones.md). Places, sensors and
// movers are drawn the same; Mixed scenes are byte-identical to those before the option.
enum class Traffic { Mixed, Doorways };
const char* to_string(Traffic traffic);

// What was drawn, for the file's header comment and the benchmark's breakdowns.
struct RandomFacts {
    uint64_t seed = 0;
    PlaceKind place = PlaceKind::Office;
    std::string model;  // "OS-1-32"
    bool wall_mount = true;
    int groups = 0, crossings = 0, walk_ins = 0, sits = 0, runners = 0, children = 0, standers = 0;
    Traffic traffic = Traffic::Mixed;
};

// How a generated scene's sensor and clothes are drawn (issue 16). With SensorModel::Ouster the
// sensor gets the fitted `ouster` model and the persons realistic clothes (some in black, some
// with retro-reflective stripes), drawn from a stream of their own: place, sensor, persons and
// paths stay those of the default scene of the same seed, whose bytes do not change.
struct RandomOptions {
    SensorModel model = SensorModel::Ideal;
    Traffic traffic = Traffic::Mixed;  // sim --traffic
};

Scenario random_scenario(uint64_t seed, RandomFacts* facts = nullptr,
                         const RandomOptions& options = {});

// The scenario as a YAML file in the schema; parse_scenario(scenario_yaml(s)) gives s back
// (numbers to 3 decimals). `header` lines are written first as comments.
std::string scenario_yaml(const Scenario& scenario, const std::string& header = "");
// A one-paragraph header for a generated scene: seed, place, sensor, mount, behaviours.
std::string random_header(const RandomFacts& facts, const Scenario& scenario);

}  // namespace persontrack::sim
