// The generator's sensor: a built-in model, lidar mode and profile, and a mount on a wall or
// mid-room, 0.5-4 m high, tilted up to 20 degrees in pitch and roll, at any yaw.
#include <algorithm>

#include "persontrack/sim/builtin_sensors.h"
#include "random_draw.h"

namespace persontrack::sim::gen {
namespace {

bool inside_object(const Scenario& sc, P2 p, double pad) {
    for (const ObjectSpec& o : sc.objects)
        if (std::abs(o.at[0] - p[0]) < 0.5 * o.size[0] + pad &&
            std::abs(o.at[1] - p[1]) < 0.5 * o.size[1] + pad)
            return true;
    return false;
}

// A point 0.15 m off a wall, its yaw facing into the room within +-60 degrees.
void wall_mount(Draw& d, const Scenario& sc, P2& at, double& yaw) {
    const double L = sc.room.size[0], W = sc.room.size[1];
    for (int tries = 0; tries < 50; ++tries) {
        const int wall = d.integer(0, 3);
        const double off = 0.15;
        if (wall == 0) at = {d.uniform(0.3, L - 0.3), off}, yaw = 90;
        if (wall == 1) at = {d.uniform(0.3, L - 0.3), W - off}, yaw = -90;
        if (wall == 2) at = {off, d.uniform(0.3, W - 0.3)}, yaw = 0;
        if (wall == 3) at = {L - off, d.uniform(0.3, W - 0.3)}, yaw = 180;
        yaw += d.uniform(-60, 60);
        if (!inside_object(sc, at, 0.3)) return;
    }
}

}  // namespace

void draw_sensor(Draw& d, Scenario& sc, FreeSpace& space, RandomFacts& facts) {
    SensorSpec& s = sc.sensor;
    const auto& models = builtin_sensors();
    facts.model = models[size_t(d.integer(0, int(models.size()) - 1))].model;
    s.metadata = "builtin:" + facts.model;
    // 1024-column modes as often as the others together: the sensors' default.
    static const std::vector<std::string> modes = {"512x10",  "512x20",  "1024x10", "1024x10",
                                                   "1024x20", "1024x20", "2048x10"};
    s.lidar_mode = d.pick(modes);
    s.profile = d.chance(0.5) ? "LEGACY" : "RNG19_RFL8_SIG16_NIR16";
    facts.wall_mount = d.chance(0.6);
    double yaw = 0;
    P2 at{1, 1};
    if (facts.wall_mount) {
        wall_mount(d, sc, at, yaw);
    } else {  // mid-room, on a pole or stand
        if (!space.random_free(d, at, 200)) at = {0.5 * sc.room.size[0], 0.5 * sc.room.size[1]};
        yaw = d.uniform(-180, 180);
    }
    s.position = {Draw::r3(at[0]), Draw::r3(at[1])};
    s.yaw_deg = Draw::r3(yaw);
    using namespace random_limits;
    const double top = std::min(kMaxMountHeight, sc.room.height - 0.2);
    s.height = Draw::r3(d.uniform(kMinMountHeight, top));
    // Level (within 2 degrees) on 40 % of mounts; else tilted, high mounts mostly pitched down.
    if (d.chance(0.4)) {
        s.pitch_deg = Draw::r3(d.uniform(-2, 2));
        s.roll_deg = Draw::r3(d.uniform(-2, 2));
    } else {
        const bool down = s.height > 2.0 ? d.chance(0.85) : d.chance(0.5);
        s.pitch_deg = Draw::r3(down ? d.uniform(0, kMaxTiltDeg) : d.uniform(-kMaxTiltDeg, 0));
        s.roll_deg =
            Draw::r3(d.chance(0.3) ? d.uniform(-kMaxTiltDeg, kMaxTiltDeg) : d.uniform(-5, 5));
    }
    space.block_disc(s.position, 0.9);  // nobody walks through the stand or the sensor
}

}  // namespace persontrack::sim::gen
