// Test helper: the simulated demo walk with a line and a count zone in the room's frame, and the
// persontrackd arguments that replay it in a loop with the sensor placed in that room.
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include "daemon/loopback_daemon.h"
#include "persontrack/sim/scenario.h"
#include "persontrack/sim/simulator.h"
#include "support/paths.h"

namespace pt_test {

// The demo walk (room frame: sensor at (0.6, 3.5), 1.3 m up), 40 frames (4 s): the walker is
// first seen near (4.6, 5), crosses the line `aisle` (y=3.8) going south and enters the count
// zone `south` (south of y=3). Written once per test process.
struct ZonesWalk {
    std::string pcap, meta, zones;
};

inline const ZonesWalk& zones_walk() {
    static ZonesWalk s;
    if (!s.pcap.empty()) return s;
    const auto dir = scratch_dir("zones-walk");
    s = {(dir / "walk.pcap").string(), (dir / "walk.json").string(), (dir / "zones.yaml").string()};
    auto scenario = persontrack::sim::load_scenario(
        (source_dir() / "tools" / "scenarios" / "demo-512x10.yaml").string());
    persontrack::sim::Simulator sim(scenario, 1);
    persontrack::sim::write_simulation(sim, s.pcap, "", s.meta, 40);
    std::ofstream(s.zones) << "zones:\n"
                              "  - {name: aisle, kind: line, line: [[3, 3.8], [8, 3.8]]}\n"
                              "  - {name: south, kind: count, polygon: [[4, 0.5], [9, 0.5], "
                              "[9, 3], [4, 3]]}\n";
    return s;
}

// persontrackd replaying the walk in a loop with its zones and the site pose, then `extra`.
inline std::vector<std::string> zones_walk_args(const std::vector<std::string>& extra) {
    const ZonesWalk& s = zones_walk();
    std::vector<std::string> a = {
        "--replay",  s.pcap,       "--loop", "--set",      "zones.file=" + s.zones,
        "--set",     "site.x=0.6", "--set",  "site.y=3.5", "--set",
        "site.z=1.3"};
    a.insert(a.end(), extra.begin(), extra.end());
    return loopback_daemon_args(s.meta, a);
}

}  // namespace pt_test
