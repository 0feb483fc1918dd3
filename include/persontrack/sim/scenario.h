// A scenario file (tools/scenarios/*.yaml, schema in tools/scenarios/README.md) as plain data.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "persontrack/sim/material.h"

namespace persontrack::sim {

// Thrown for a scenario that cannot be simulated; what() is one line "file:line: field: why".
struct ScenarioError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

using P2 = std::array<double, 2>;

// The sensor bumped or re-aimed: a smooth rotation by these angles from `at` over `over` seconds.
struct SensorTurn {
    double at = 0, over = 0.5;                        // s
    double yaw_deg = 0, pitch_deg = 0, roll_deg = 0;  // added to the mounting angles
};

// A vibrating mount: the sensor's axis circles with this angular amplitude (pitch and yaw).
struct SensorVibration {
    double amplitude_deg = 0, frequency_hz = 10;
    double from = 0, to = 1e9;  // s
};

struct SensorMotion {
    std::vector<SensorTurn> turns;
    SensorVibration vibration;
    bool any() const { return !turns.empty() || vibration.amplitude_deg > 0; }
};

// How returns are made of the cast: "ideal" (flat noise, random dropout, min range 0.8 m) or
// "ouster" (fitted to the real captures, sim/sensor_response.h; ignores range_noise, dropout and
// min_range).
enum class SensorModel : uint8_t { Ideal, Ouster };

struct SensorSpec {
    std::string metadata = "builtin:OS-1-32";  // or a metadata JSON path (relative to the file)
    std::string lidar_mode = "1024x10";        // 512x10, 512x20, 1024x10, 1024x20, 2048x10
    std::string profile = "LEGACY";            // LEGACY or RNG19_RFL8_SIG16_NIR16
    P2 position{0.6, 3.5};                     // sensor base in room coordinates, metres
    double height = 1.3;                       // sensor frame origin above the floor, metres
    double yaw_deg = 0, pitch_deg = 0, roll_deg = 0;
    // Ouster azimuth_window in encoder degrees [from, to] (may wrap); columns outside carry no
    // data and packets wholly outside are not sent. [90, 270] is the half in front (+x).
    std::array<double, 2> azimuth_window{0, 360};
    double range_noise_m = 0.011;  // 1-sigma, OS1 data sheet
    double min_range_m = 0.8;
    double max_range_m = 100.0;
    double dropout = 0.002;  // random missing returns everywhere
    double accel_noise_g = 0.002, gyro_noise_dps = 0.05;
    int frame_id_start = 0;
    double time_start_s = 100.0;  // sensor clock at frame 0 (TIME_FROM_INTERNAL_OSC)
    double clock_offset_s = 0;    // added to the sensor clock: sensors of one site disagree
    uint32_t init_id = 7340033;
    std::string prod_sn = "992101000280";
    SensorMotion motion;  // none by default: the sensor stays as mounted
    SensorModel model = SensorModel::Ideal;
};

enum class Wall : uint8_t { South, North, West, East };  // y=0, y=W, x=0, x=L
const char* to_string(Wall wall);

struct Doorway {
    Wall wall = Wall::North;
    double at = 0;  // centre along the wall, metres from the room's origin corner
    double width = 0.9;
    double height = 2.1;
};

struct RoomSpec {
    P2 size{12.0, 7.0};  // L along x, W along y
    double height = 2.8;
    std::string wall_material = "wall", floor_material = "carpet", ceiling_material = "ceiling";
    std::vector<Doorway> doorways;
    double corridor_depth = 2.0;  // a doorway opens onto a corridor this deep
};

struct ObjectSpec {
    std::string name;
    std::string type = "box";             // box or cylinder
    P2 at{0, 0};                          // footprint centre
    double z = 0;                         // base above the floor
    std::array<double, 3> size{1, 1, 1};  // box: length (x), width (y), height
    double radius = 0.2;                  // cylinder
    double yaw_deg = 0;
    std::string material = "wood";
};

enum class ActionKind {
    Walk,
    Stand,
    Turn,
    Crouch,
    Jump,
    JumpingJacks,
    Stretch,
    Sit,
    Pick,
    Place,
    WaitUntil
};

struct Action {
    ActionKind kind = ActionKind::Stand;
    int line = 0, column = 0;      // in the scenario file (1-based), for messages
    std::vector<P2> path;          // walk
    double speed = 1.2;            // walk, m/s
    double duration = 1.0;         // stand, crouch, jumping_jacks, stretch, sit; wait_until: time
    double heading_deg = 0;        // turn: absolute heading
    int count = 1;                 // jump
    std::string direction = "up";  // stretch: up, left, right, forward, back, all
    std::string prop;              // pick/place
};

struct PersonSpec {
    int id = 1;
    double height = 1.75;  // 1.5-2.0 m
    double build = 1.0;    // width scale, 0.8-1.3
    P2 start{0, 0};
    double heading_deg = 0;
    double appear = 0;    // seconds; absent before
    double vanish = 1e9;  // absent after
    std::string shirt = "cotton_dark", trousers = "denim", skin = "skin", hair = "hair";
    std::string stripes;  // material of two bands round the torso (a safety vest), "" none
    std::vector<Action> script;
};

struct PropSpec {  // a box a person can pick up and put down
    std::string name;
    P2 at{0, 0};
    std::array<double, 3> size{0.4, 0.3, 0.3};
    std::string material = "cardboard";
};

struct MoverSpec {
    int id = 101;
    std::string kind = "cart";  // cart, chair, door
    // cart/chair: moves along path at speed from start_time
    std::vector<P2> path;
    double speed = 0.8;
    double start_time = 0;
    std::string material = "metal";
    // door: hinge point, panel width, angles and swing period
    P2 hinge{0, 0};
    double width = 0.9, door_height = 2.0;
    double closed_deg = 0, open_deg = 90, period = 6.0;
};

struct Scenario {
    std::string name;
    std::string description;
    std::string source;               // file path it was read from ("" when parsed from text)
    std::string base_dir;             // for relative metadata paths
    double duration = 20;             // seconds
    SensorSpec sensor;                // the only sensor, or sensors[0]
    std::vector<SensorSpec> sensors;  // `sensors:` (several, poses in the site = room frame)
    RoomSpec room;
    std::vector<Material> materials;  // built-ins plus the file's own
    std::vector<ObjectSpec> objects;
    std::vector<PropSpec> props;
    std::vector<PersonSpec> persons;
    std::vector<MoverSpec> movers;
};

Scenario load_scenario(const std::string& path);  // throws ScenarioError (file missing too)
Scenario parse_scenario(const std::string& yaml_text, const std::string& source_name = "<text>",
                        const std::string& base_dir = ".");

}  // namespace persontrack::sim
