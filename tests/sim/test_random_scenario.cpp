// `persontrack sim --random SEED` (issue 14): the generator is reproducible, draws within its
// documented ranges (random_limits) over many seeds, covers every place, sensor, mode, profile
// and behaviour, and every scene it makes parses back to itself and simulates.
#include <algorithm>
#include <catch2/catch.hpp>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "persontrack/ouster/metadata.h"
#include "persontrack/sim/builtin_sensors.h"
#include "persontrack/sim/motion.h"
#include "persontrack/sim/random_scenario.h"
#include "persontrack/sim/simulator.h"
#include "support/paths.h"

using namespace persontrack;
namespace lim = sim::random_limits;

namespace {

constexpr int kSeeds = 300;

std::string yaml_of(uint64_t seed) {
    sim::RandomFacts f;
    const auto sc = sim::random_scenario(seed, &f);
    return sim::scenario_yaml(sc, sim::random_header(f, sc));
}

// Every stand and sit of a script, and the longest standing still from the script's start.
void check_person(const sim::PersonSpec& p, double duration) {
    INFO("person " << p.id);
    CHECK(p.height >= lim::kMinPersonHeight);
    CHECK(p.height <= lim::kMaxPersonHeight);
    CHECK(p.build >= lim::kMinBuild);
    CHECK(p.build <= lim::kMaxBuild);
    CHECK(p.appear < duration);
    for (const auto& a : p.script) {
        if (a.kind == sim::ActionKind::Walk) {
            CHECK(a.speed > 0);
            CHECK(a.speed <= lim::kMaxSpeed);
        }
        if (a.kind == sim::ActionKind::Stand) CHECK(a.duration <= lim::kMaxStand);
    }
}

}  // namespace

TEST_CASE("the same seed gives the same scenario bytes, other seeds other scenes",
          "[sim][random]") {
    std::set<std::string> distinct;
    for (uint64_t seed = 1; seed <= 20; ++seed) {
        const std::string a = yaml_of(seed), b = yaml_of(seed);
        CHECK(a == b);
        distinct.insert(a);
    }
    CHECK(distinct.size() == 20);
}

TEST_CASE("generated scenes stay within the documented ranges over many seeds", "[sim][random]") {
    std::set<std::string> places, models, modes, profiles;
    int children = 0, runners = 0, groups = 0, crossings = 0, walk_ins = 0, sits = 0, standers = 0,
        empty = 0, wall = 0, tilted = 0, doors = 0, carts = 0, chairs = 0, glass = 0,
        long_scenes = 0, persons_max = 0;
    for (uint64_t seed = 1; seed <= kSeeds; ++seed) {
        INFO("seed " << seed);
        sim::RandomFacts f;
        const sim::Scenario sc = sim::random_scenario(seed, &f);
        CHECK(((sc.duration >= lim::kMinDuration && sc.duration <= lim::kMaxDuration) ||
               sc.duration == lim::kLongDuration));
        long_scenes += sc.duration == lim::kLongDuration;
        CHECK(sc.room.size[0] <= lim::kMaxRoomLength);
        CHECK(sc.room.size[1] <= lim::kMaxRoomWidth);
        const auto& s = sc.sensor;
        CHECK(s.height >= lim::kMinMountHeight);
        CHECK(s.height <= lim::kMaxMountHeight);
        CHECK(s.height < sc.room.height);
        CHECK(std::abs(s.pitch_deg) <= lim::kMaxTiltDeg);
        CHECK(std::abs(s.roll_deg) <= lim::kMaxTiltDeg);
        CHECK(s.position[0] > 0);
        CHECK(s.position[1] > 0);
        CHECK(s.position[0] < sc.room.size[0]);
        CHECK(s.position[1] < sc.room.size[1]);
        CHECK(sim::builtin_sensor_metadata(f.model) != nullptr);
        CHECK(s.metadata == "builtin:" + f.model);
        const int n = int(sc.persons.size());
        CHECK(n <= lim::kMaxPersons);
        persons_max = std::max(persons_max, n);
        empty += n == 0;
        for (const auto& p : sc.persons) check_person(p, sc.duration);
        places.insert(sim::to_string(f.place));
        models.insert(f.model);
        modes.insert(s.lidar_mode);
        profiles.insert(s.profile);
        children += f.children;
        runners += f.runners;
        groups += f.groups;
        crossings += f.crossings;
        walk_ins += f.walk_ins;
        sits += f.sits;
        standers += f.standers;
        wall += f.wall_mount;
        tilted += std::max(std::abs(s.pitch_deg), std::abs(s.roll_deg)) > 10;
        for (const auto& m : sc.movers) {
            doors += m.kind == "door";
            carts += m.kind == "cart";
            chairs += m.kind == "chair";
        }
        for (const auto& o : sc.objects) glass += o.material == "glass_pane";
    }
    // Every kind of place, sensor, mode and profile, and every behaviour, occurs.
    CHECK(places.size() == 6);
    CHECK(models.size() == sim::builtin_sensors().size());
    CHECK(modes == std::set<std::string>{"512x10", "512x20", "1024x10", "1024x20", "2048x10"});
    CHECK(profiles.size() == 2);
    for (int count : {children, runners, groups, crossings, walk_ins, sits, standers, empty, doors,
                      carts, chairs, glass, tilted, long_scenes})
        CHECK(count > 0);
    CHECK(wall > kSeeds / 4);
    CHECK(wall < 3 * kSeeds / 4);
    CHECK(persons_max >= 15);
}

TEST_CASE("groups walk side by side 0.5-0.8 m apart", "[sim][random]") {
    int pairs = 0;
    for (uint64_t seed = 1; seed <= 100; ++seed) {
        const sim::Scenario sc = sim::random_scenario(seed);
        const sim::Timeline tl = sim::build_timeline(sc);
        // Persons present from the start within 0.85 m of each other, with the same heading and
        // script shape (walk-ins from one doorway share a start but appear later).
        for (size_t i = 0; i + 1 < sc.persons.size(); ++i) {
            const auto &a = sc.persons[i], &b = sc.persons[i + 1];
            const double gap = std::hypot(a.start[0] - b.start[0], a.start[1] - b.start[1]);
            if (a.heading_deg != b.heading_deg || gap > 0.85 || a.appear > 0 || b.appear > 0 ||
                a.script.size() != b.script.size())
                continue;
            INFO("seed " << seed << " persons " << a.id << ", " << b.id);
            CHECK(gap >= lim::kMinGroupGap - 0.01);
            for (double t : {1.0, 3.0, 7.0}) {  // still side by side while they walk
                const auto sa = sim::person_state(tl.persons[i], t);
                const auto sb = sim::person_state(tl.persons[i + 1], t);
                CHECK(std::hypot(sa.x - sb.x, sa.y - sb.y) == Approx(gap).margin(0.02));
            }
            ++pairs;
        }
    }
    CHECK(pairs > 0);
}

TEST_CASE("every generated scenario parses back to the same scene", "[sim][random]") {
    for (uint64_t seed = 1; seed <= kSeeds; ++seed) {
        INFO("seed " << seed);
        const sim::Scenario drawn = sim::random_scenario(seed);
        const std::string yaml = sim::scenario_yaml(drawn);
        sim::Scenario back;
        REQUIRE_NOTHROW(back = sim::parse_scenario(yaml, "random.yaml"));
        CHECK(sim::scenario_yaml(back) == yaml);  // numbers were drawn at the file's precision
        CHECK_NOTHROW(sim::build_timeline(back));
    }
}

TEST_CASE("generated scenes of every sensor simulate, with persons returning points",
          "[sim][random]") {
    // One seed per built-in model, each simulated for two frames a few seconds in.
    std::set<std::string> done;
    int with_points = 0;
    for (uint64_t seed = 1; seed <= 200 && done.size() < sim::builtin_sensors().size(); ++seed) {
        sim::RandomFacts f;
        sim::Scenario sc = sim::random_scenario(seed, &f);
        if (done.count(f.model) || sc.persons.empty() || sc.sensor.lidar_mode == "2048x10")
            continue;
        done.insert(f.model);
        INFO("seed " << seed << " " << f.model);
        sc = sim::parse_scenario(sim::scenario_yaml(sc), "random.yaml");
        sim::Simulator s(sc, 1);
        CHECK(s.info().prod_line.rfind(f.model.substr(0, 4), 0) == 0);
        sim::SimFrame fr;
        for (int i : {s.frame_count() / 4, s.frame_count() / 4 + 1}) {
            s.frame(i, fr);
            CHECK(int(fr.scan.w) == s.info().columns_per_frame);
            CHECK(!s.datagrams(fr).empty());
            for (const auto& p : fr.truth.persons) with_points += p.points > 0;
        }
    }
    CHECK(done.size() == sim::builtin_sensors().size());
    CHECK(with_points > 0);
}

TEST_CASE("built-in sensors carry the beam tables of the real units", "[sim][random]") {
    PT_REQUIRE_SAMPLES();
    const std::map<std::string, std::string> files = {
        {"OS-0-32", "OS-0-32-U1_v2.2.0_1024x10.json"},
        {"OS-0-128", "OS-0-128-U1_v2.3.0_1024x10.json"},
        {"OS-1-32", "OS-1-32-G_v2.1.1_1024x10.json"},
        {"OS-2-32", "OS-2-32-U0_v2.0.0_1024x10.json"},
        {"OS-2-128", "OS-2-128-U1_v2.3.0_1024x10.json"}};
    for (const auto& b : sim::builtin_sensors()) {
        INFO(b.model);
        const auto real =
            ouster::load_metadata((pt_test::samples_dir() / files.at(b.model)).string());
        const auto mine = ouster::parse_metadata(b.metadata_json);
        CHECK(mine.pixels_per_column == b.channels);
        CHECK(mine.beam_altitude_angles == real.beam_altitude_angles);
        CHECK(mine.beam_azimuth_angles == real.beam_azimuth_angles);
        CHECK(mine.pixel_shift_by_row == real.pixel_shift_by_row);
        CHECK(mine.lidar_to_sensor_transform == real.lidar_to_sensor_transform);
        CHECK(mine.lidar_origin_to_beam_origin_mm == real.lidar_origin_to_beam_origin_mm);
        CHECK(mine.prod_line == real.prod_line);
    }
}

TEST_CASE("every hand-made scenario written back by scenario_yaml simulates the same",
          "[sim][random]") {
    // The writer is the generator's, but it must hold for any scene: the suite's files and the
    // moving-sensor ones, re-written, parse to a file that writes identically and give the same
    // truth and ranges.
    std::vector<std::filesystem::path> files;
    for (const char* dir : {"tools/scenarios", "tests/scenarios"})
        for (const auto& e : std::filesystem::directory_iterator(pt_test::source_dir() / dir))
            if (e.path().extension() == ".yaml") files.push_back(e.path());
    REQUIRE(files.size() >= 12);
    for (const auto& f : files) {
        INFO(f.filename().string());
        const sim::Scenario orig = sim::load_scenario(f.string());
        const std::string yaml = sim::scenario_yaml(orig);
        const sim::Scenario back = sim::parse_scenario(yaml, f.string(), f.parent_path().string());
        CHECK(sim::scenario_yaml(back) == yaml);
        sim::Simulator a(orig, 1), b(back, 1);
        REQUIRE(a.frame_count() == b.frame_count());
        sim::SimFrame fa, fb;
        const int i = a.frame_count() / 2;
        a.frame(i, fa);
        b.frame(i, fb);
        CHECK(sim::truth_line(fa.truth) == sim::truth_line(fb.truth));
        CHECK(fa.scan.range == fb.scan.range);
    }
}

TEST_CASE("sim --random --model ouster: the same scene on the ouster model, realistic clothing",
          "[sim][random]") {
    // Issue 16: the generated scenes measured on the fitted sensor model must be the scenes of
    // the default draw (place, sensor, persons, paths), only the model and clothes differing.
    sim::RandomOptions ouster;
    ouster.model = sim::SensorModel::Ouster;
    int black = 0, striped = 0, persons = 0;
    for (uint64_t seed = 1; seed <= 40; ++seed) {
        INFO("seed " << seed);
        const sim::Scenario plain = sim::random_scenario(seed);
        sim::Scenario real = sim::random_scenario(seed, nullptr, ouster);
        CHECK(plain.sensor.model == sim::SensorModel::Ideal);
        CHECK(real.sensor.model == sim::SensorModel::Ouster);
        const std::string yaml = sim::scenario_yaml(real);
        sim::Scenario back;
        REQUIRE_NOTHROW(back = sim::parse_scenario(yaml, "random.yaml"));
        CHECK(sim::scenario_yaml(back) == yaml);
        REQUIRE(real.persons.size() == plain.persons.size());
        for (size_t i = 0; i < real.persons.size(); ++i) {
            const auto &p = plain.persons[i], &r = real.persons[i];
            CHECK(p.shirt != "cotton_black");  // the default draw has no black and no stripes
            CHECK(p.stripes.empty());
            black += r.shirt == "cotton_black" || r.trousers == "cotton_black";
            striped += r.stripes == "retro_tape";
            ++persons;
            real.persons[i].shirt = p.shirt;
            real.persons[i].trousers = p.trousers;
            real.persons[i].stripes = p.stripes;
        }
        real.sensor.model = sim::SensorModel::Ideal;
        CHECK(sim::scenario_yaml(real) == sim::scenario_yaml(plain));  // nothing else differs
    }
    // Some persons in black, fewer with stripes, most dressed as drawn.
    CHECK(black > persons / 5);
    CHECK(black < persons * 2 / 3);
    CHECK(striped > 0);
    CHECK(striped < persons / 4);
}

TEST_CASE("traffic doorways: the same place and sensor, walk-ins through the doorways",
          "[sim][random]") {
    // Over 60 seeds: the place, sensor and mount are the mixed scene's; in a place with a
    // doorway every person appears in a corridor (outside the room) after the start, and about
    // half walk out into a corridor again at the end (and vanish there when the scene goes on);
    // a place without one keeps the mixed persons.
    sim::RandomOptions doorways;
    doorways.traffic = sim::Traffic::Doorways;
    int scenes = 0, persons = 0, leaving = 0, gone = 0;
    for (uint64_t seed = 1; seed <= 60; ++seed) {
        INFO("seed " << seed);
        const sim::Scenario mixed = sim::random_scenario(seed);
        const sim::Scenario doors = sim::random_scenario(seed, nullptr, doorways);
        CHECK(sim::scenario_yaml(doors).find("room:") != std::string::npos);
        CHECK(doors.room.size == mixed.room.size);
        CHECK(doors.sensor.lidar_mode == mixed.sensor.lidar_mode);
        CHECK(doors.sensor.position == mixed.sensor.position);
        CHECK(doors.objects.size() == mixed.objects.size());
        if (doors.room.doorways.empty()) {
            CHECK(sim::scenario_yaml(doors) == sim::scenario_yaml(mixed));
            continue;
        }
        ++scenes;
        CHECK(doors.persons.size() >= 4);
        for (const auto& p : doors.persons) {
            const bool outside = p.start[0] < 0 || p.start[1] < 0 ||
                                 p.start[0] > doors.room.size[0] || p.start[1] > doors.room.size[1];
            CHECK(outside);
            CHECK(p.appear > 0);
            ++persons;
            gone += p.vanish < doors.duration;   // out of the scene once out of the room
            const auto& last = p.script.back();  // walks back out into a corridor
            if (last.kind == sim::ActionKind::Walk) {
                const auto& q = last.path.back();
                leaving +=
                    q[0] < 0 || q[1] < 0 || q[0] > doors.room.size[0] || q[1] > doors.room.size[1];
            }
        }
    }
    CHECK(scenes > 20);
    CHECK(leaving > persons / 3);
    CHECK(gone > 0);
    CHECK(gone <= leaving);
}
