// A Scenario written back as a scenario file (tools/scenarios/README.md): fixed key order and
// 3-decimal numbers, so the same scenario always gives the same bytes.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "persontrack/sim/random_scenario.h"

namespace persontrack::sim {
namespace {

std::string num(double v) {
    if (std::abs(v) < 0.0005) v = 0.0;  // no "-0"
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3f", v);
    std::string s = buf;
    while (s.back() == '0') s.pop_back();  // 1.500 -> 1.5, 2.000 -> 2
    if (s.back() == '.') s.pop_back();
    return s;
}

std::string pt(const P2& p) { return "[" + num(p[0]) + ", " + num(p[1]) + "]"; }

std::string path(const std::vector<P2>& ps) {
    std::string s = "[";
    for (size_t i = 0; i < ps.size(); ++i) s += (i ? ", " : "") + pt(ps[i]);
    return s + "]";
}

std::string quoted(const std::string& s) {
    std::string q = "\"";
    for (char c : s) q += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
    return q + "\"";
}

void write_sensor(std::ostream& o, const SensorSpec& s) {
    o << "sensor:\n  metadata: " << s.metadata << "\n  lidar_mode: " << s.lidar_mode
      << "\n  profile: " << s.profile << "\n  position: " << pt(s.position)
      << "\n  height: " << num(s.height) << "\n  yaw: " << num(s.yaw_deg)
      << "\n  pitch: " << num(s.pitch_deg) << "\n  roll: " << num(s.roll_deg) << "\n";
    if (s.azimuth_window[0] != 0 || s.azimuth_window[1] != 360)
        o << "  azimuth_window: [" << num(s.azimuth_window[0]) << ", " << num(s.azimuth_window[1])
          << "]\n";
    if (s.model == SensorModel::Ouster) o << "  model: ouster\n";
    const SensorSpec d;
    if (s.range_noise_m != d.range_noise_m) o << "  range_noise: " << num(s.range_noise_m) << "\n";
    if (s.min_range_m != d.min_range_m) o << "  min_range: " << num(s.min_range_m) << "\n";
    if (s.max_range_m != d.max_range_m) o << "  max_range: " << num(s.max_range_m) << "\n";
    if (s.dropout != d.dropout) o << "  dropout: " << num(s.dropout) << "\n";
    if (s.accel_noise_g != d.accel_noise_g)
        o << "  accel_noise_g: " << num(s.accel_noise_g) << "\n";
    if (s.gyro_noise_dps != d.gyro_noise_dps)
        o << "  gyro_noise_dps: " << num(s.gyro_noise_dps) << "\n";
    if (s.frame_id_start != d.frame_id_start) o << "  frame_id_start: " << s.frame_id_start << "\n";
    if (s.time_start_s != d.time_start_s) o << "  time_start: " << num(s.time_start_s) << "\n";
    if (s.init_id != d.init_id) o << "  init_id: " << s.init_id << "\n";
    if (s.prod_sn != d.prod_sn) o << "  prod_sn: \"" << s.prod_sn << "\"\n";
    if (!s.motion.any()) return;
    o << "  motion:\n";
    if (!s.motion.turns.empty()) o << "    turns:\n";
    for (const SensorTurn& t : s.motion.turns)
        o << "      - {at: " << num(t.at) << ", over: " << num(t.over)
          << ", yaw: " << num(t.yaw_deg) << ", pitch: " << num(t.pitch_deg)
          << ", roll: " << num(t.roll_deg) << "}\n";
    const SensorVibration& v = s.motion.vibration;
    if (v.amplitude_deg > 0)
        o << "    vibration: {amplitude: " << num(v.amplitude_deg)
          << ", frequency: " << num(v.frequency_hz) << ", from: " << num(v.from)
          << ", to: " << num(std::min(v.to, 3600.0)) << "}\n";
}

void write_room(std::ostream& o, const RoomSpec& r) {
    o << "room:\n  size: " << pt(r.size) << "\n  height: " << num(r.height)
      << "\n  wall_material: " << r.wall_material << "\n  floor_material: " << r.floor_material
      << "\n  ceiling_material: " << r.ceiling_material
      << "\n  corridor_depth: " << num(r.corridor_depth) << "\n";
    if (r.doorways.empty()) return;
    o << "  doorways:\n";
    for (const Doorway& d : r.doorways)
        o << "    - {wall: " << to_string(d.wall) << ", at: " << num(d.at)
          << ", width: " << num(d.width) << ", height: " << num(d.height) << "}\n";
}

// Only materials that are not built-ins (or differ from them) are written.
void write_materials(std::ostream& o, const std::vector<Material>& ms) {
    const auto builtin = default_materials();
    std::ostringstream body;
    for (const Material& m : ms) {
        const int b = find_material(builtin, m.name);
        if (b >= 0 && builtin[size_t(b)].reflectivity == m.reflectivity &&
            builtin[size_t(b)].dropout == m.dropout && builtin[size_t(b)].ambient == m.ambient)
            continue;
        body << "  " << m.name << ": {reflectivity: " << num(m.reflectivity)
             << ", dropout: " << num(m.dropout) << ", ambient: " << num(m.ambient) << "}\n";
    }
    if (!body.str().empty()) o << "materials:\n" << body.str();
}

void write_objects(std::ostream& o, const std::vector<ObjectSpec>& objs) {
    if (objs.empty()) return;
    o << "objects:\n";
    for (const ObjectSpec& b : objs) {
        o << "  - {name: " << b.name;
        if (b.type == "cylinder")
            o << ", type: cylinder, at: " << pt(b.at) << ", radius: " << num(b.radius)
              << ", height: " << num(b.size[2]);
        else
            o << ", at: " << pt(b.at) << ", size: [" << num(b.size[0]) << ", " << num(b.size[1])
              << ", " << num(b.size[2]) << "]";
        if (b.z != 0) o << ", z: " << num(b.z);
        if (b.yaw_deg != 0) o << ", yaw: " << num(b.yaw_deg);
        o << ", material: " << b.material << "}\n";
    }
}

void write_props(std::ostream& o, const std::vector<PropSpec>& props) {
    if (props.empty()) return;
    o << "props:\n";
    for (const PropSpec& p : props)
        o << "  - {name: " << p.name << ", at: " << pt(p.at) << ", size: [" << num(p.size[0])
          << ", " << num(p.size[1]) << ", " << num(p.size[2]) << "], material: " << p.material
          << "}\n";
}

void write_action(std::ostream& o, const Action& a) {
    switch (a.kind) {
        case ActionKind::Walk:
            o << "      - walk: " << path(a.path) << "\n        speed: " << num(a.speed) << "\n";
            return;
        case ActionKind::Stand:
            o << "      - stand: " << num(a.duration) << "\n";
            return;
        case ActionKind::Sit:
            o << "      - sit: " << num(a.duration) << "\n";
            return;
        case ActionKind::Crouch:
            o << "      - crouch: " << num(a.duration) << "\n";
            return;
        case ActionKind::JumpingJacks:
            o << "      - jumping_jacks: " << num(a.duration) << "\n";
            return;
        case ActionKind::Turn:
            o << "      - turn: " << num(a.heading_deg) << "\n";
            return;
        case ActionKind::Jump:
            o << "      - jump: " << a.count << "\n";
            return;
        case ActionKind::Stretch:
            o << "      - stretch: " << a.direction << "\n        duration: " << num(a.duration)
              << "\n";
            return;
        case ActionKind::Pick:
            o << "      - pick: " << a.prop << "\n";
            return;
        case ActionKind::Place:
            o << "      - place: " << a.prop << "\n";
            return;
        case ActionKind::WaitUntil:
            o << "      - wait_until: " << num(a.duration) << "\n";
            return;
    }
}

void write_persons(std::ostream& o, const std::vector<PersonSpec>& ps) {
    if (ps.empty()) return;
    o << "persons:\n";
    for (const PersonSpec& p : ps) {
        o << "  - id: " << p.id << "\n    height: " << num(p.height)
          << "\n    build: " << num(p.build) << "\n    start: " << pt(p.start)
          << "\n    heading: " << num(p.heading_deg) << "\n";
        if (p.appear != 0) o << "    appear: " << num(p.appear) << "\n";
        if (p.vanish < 1e8) o << "    vanish: " << num(p.vanish) << "\n";
        o << "    shirt: " << p.shirt << "\n    trousers: " << p.trousers
          << "\n    skin: " << p.skin << "\n    hair: " << p.hair << "\n";
        if (!p.stripes.empty()) o << "    stripes: " << p.stripes << "\n";
        if (p.script.empty()) continue;
        o << "    script:\n";
        for (const Action& a : p.script) write_action(o, a);
    }
}

void write_movers(std::ostream& o, const std::vector<MoverSpec>& ms) {
    if (ms.empty()) return;
    o << "movers:\n";
    for (const MoverSpec& m : ms) {
        o << "  - {id: " << m.id << ", kind: " << m.kind;
        if (m.kind == "door")
            o << ", hinge: " << pt(m.hinge) << ", width: " << num(m.width)
              << ", height: " << num(m.door_height) << ", closed: " << num(m.closed_deg)
              << ", open: " << num(m.open_deg) << ", period: " << num(m.period);
        else
            o << ", path: " << path(m.path) << ", speed: " << num(m.speed);
        if (m.start_time != 0) o << ", start_time: " << num(m.start_time);
        o << ", material: " << m.material << "}\n";
    }
}

}  // namespace

std::string scenario_yaml(const Scenario& s, const std::string& header) {
    std::ostringstream o;
    std::istringstream h(header);
    for (std::string line; std::getline(h, line);) o << "# " << line << "\n";
    if (!s.name.empty()) o << "name: " << s.name << "\n";
    if (!s.description.empty()) o << "description: " << quoted(s.description) << "\n";
    o << "duration: " << num(s.duration) << "\n";
    write_sensor(o, s.sensor);
    write_room(o, s.room);
    write_materials(o, s.materials);
    write_objects(o, s.objects);
    write_props(o, s.props);
    write_persons(o, s.persons);
    write_movers(o, s.movers);
    return o.str();
}

}  // namespace persontrack::sim
