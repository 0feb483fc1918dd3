// Scenario YAML -> plain data, rejecting unknown keys and bad values with "file:line: field: why".
#include "persontrack/sim/scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>

#include "persontrack/yaml_read.h"

namespace persontrack::sim {

namespace {

struct WallName {
    Wall wall;
    const char* name;
};
constexpr WallName kWalls[] = {
    {Wall::South, "south"}, {Wall::North, "north"}, {Wall::West, "west"}, {Wall::East, "east"}};

struct Ctx {
    std::string source;
    [[noreturn]] void fail(const YAML::Node& n, const std::string& field,
                           const std::string& why) const {
        const YAML::Mark m = n.IsDefined() ? n.Mark() : YAML::Mark::null_mark();
        throw ScenarioError(yaml::position(source, m) + ": " + field + ": " + why);
    }
    void only(const YAML::Node& n, const std::string& where,
              std::initializer_list<const char*> keys) const {
        if (!n.IsMap()) fail(n, where, "expected a mapping");
        const YAML::Node k = yaml::unknown_key(n, keys);
        if (k.IsDefined())
            fail(k, where.empty() ? k.Scalar() : where + "." + k.Scalar(), "unknown key");
    }
    double num(const YAML::Node& n, const std::string& field) const {
        const std::optional<double> v = yaml::finite_number(n);
        if (!v) fail(n, field, "expected a number, got " + yaml::shown(n));
        return *v;
    }
    std::string str(const YAML::Node& n, const std::string& field) const {
        if (!n.IsScalar()) fail(n, field, "expected a string");
        return n.as<std::string>();
    }
    P2 p2(const YAML::Node& n, const std::string& field) const {
        if (!n.IsSequence() || n.size() != 2) fail(n, field, "expected [x, y]");
        return {num(n[0], field), num(n[1], field)};
    }
    std::vector<P2> path(const YAML::Node& n, const std::string& field) const {
        std::vector<P2> out;
        if (n.IsSequence() && n.size() == 2 && n[0].IsScalar()) {
            out.push_back(p2(n, field));
            return out;
        }
        if (!n.IsSequence() || n.size() == 0) fail(n, field, "expected [[x, y], ...]");
        for (const auto& p : n) out.push_back(p2(p, field));
        return out;
    }
    void opt(const YAML::Node& m, const char* key, double& v, const std::string& where) const {
        if (m[key]) v = num(m[key], where + key);
    }
    void opt(const YAML::Node& m, const char* key, std::string& v, const std::string& where) const {
        if (m[key]) v = str(m[key], where + key);
    }
    void positive(const YAML::Node& n, double v, const std::string& field) const {
        if (!(v > 0)) fail(n, field, "must be > 0");
    }
};

void parse_motion(const Ctx& cx, const YAML::Node& n, SensorMotion& m) {
    cx.only(n, "sensor.motion", {"turns", "vibration"});
    if (n["turns"]) {
        if (!n["turns"].IsSequence()) cx.fail(n["turns"], "sensor.motion.turns", "expected a list");
        for (const auto& d : n["turns"]) {
            cx.only(d, "sensor.motion.turns[]", {"at", "over", "yaw", "pitch", "roll"});
            const std::string f = "sensor.motion.turns.";
            if (!d["at"]) cx.fail(d, f + "at", "missing");
            SensorTurn t;
            cx.opt(d, "at", t.at, f);
            cx.opt(d, "over", t.over, f);
            cx.opt(d, "yaw", t.yaw_deg, f);
            cx.opt(d, "pitch", t.pitch_deg, f);
            cx.opt(d, "roll", t.roll_deg, f);
            if (t.over < 0) cx.fail(d["over"], f + "over", "must be >= 0");
            for (double a : {t.yaw_deg, t.pitch_deg, t.roll_deg})
                if (std::abs(a) > 90) cx.fail(d, f + "yaw/pitch/roll", "-90..90 degrees");
            m.turns.push_back(t);
        }
    }
    if (n["vibration"]) {
        const YAML::Node& v = n["vibration"];
        const std::string f = "sensor.motion.vibration.";
        cx.only(v, "sensor.motion.vibration", {"amplitude", "frequency", "from", "to"});
        SensorVibration& vb = m.vibration;
        cx.opt(v, "amplitude", vb.amplitude_deg, f);
        cx.opt(v, "frequency", vb.frequency_hz, f);
        cx.opt(v, "from", vb.from, f);
        cx.opt(v, "to", vb.to, f);
        if (vb.amplitude_deg < 0 || vb.amplitude_deg > 10)
            cx.fail(v["amplitude"], f + "amplitude", "0..10 degrees");
        if (!(vb.frequency_hz > 0 && vb.frequency_hz <= 200))
            cx.fail(v["frequency"], f + "frequency", "0 < Hz <= 200");
        if (!(vb.to > vb.from)) cx.fail(v["to"] ? v["to"] : v, f + "to", "must be > from");
    }
}

void parse_sensor(const Ctx& cx, const YAML::Node& n, SensorSpec& s) {
    cx.only(
        n, "sensor",
        {"metadata", "lidar_mode",    "profile",        "position",       "height",     "yaw",
         "pitch",    "roll",          "azimuth_window", "range_noise",    "min_range",  "max_range",
         "dropout",  "accel_noise_g", "gyro_noise_dps", "frame_id_start", "time_start", "init_id",
         "prod_sn",  "motion",        "model",          "clock_offset"});
    if (n["motion"]) parse_motion(cx, n["motion"], s.motion);
    if (n["model"]) {
        std::string m;
        cx.opt(n, "model", m, "sensor.");
        if (m != "ideal" && m != "ouster") cx.fail(n["model"], "sensor.model", "ideal or ouster");
        s.model = m == "ouster" ? SensorModel::Ouster : SensorModel::Ideal;
    }
    cx.opt(n, "metadata", s.metadata, "sensor.");
    cx.opt(n, "lidar_mode", s.lidar_mode, "sensor.");
    cx.opt(n, "profile", s.profile, "sensor.");
    if (n["position"]) s.position = cx.p2(n["position"], "sensor.position");
    cx.opt(n, "height", s.height, "sensor.");
    cx.opt(n, "yaw", s.yaw_deg, "sensor.");
    cx.opt(n, "pitch", s.pitch_deg, "sensor.");
    cx.opt(n, "roll", s.roll_deg, "sensor.");
    if (n["azimuth_window"]) {
        const P2 w = cx.p2(n["azimuth_window"], "sensor.azimuth_window");
        if (w[0] < 0 || w[0] > 360 || w[1] < 0 || w[1] > 360 || w[0] == w[1])
            cx.fail(n["azimuth_window"], "sensor.azimuth_window",
                    "[from, to] in degrees 0..360, from != to");
        s.azimuth_window = {w[0], w[1]};
    }
    cx.opt(n, "range_noise", s.range_noise_m, "sensor.");
    cx.opt(n, "min_range", s.min_range_m, "sensor.");
    cx.opt(n, "max_range", s.max_range_m, "sensor.");
    cx.opt(n, "dropout", s.dropout, "sensor.");
    cx.opt(n, "accel_noise_g", s.accel_noise_g, "sensor.");
    cx.opt(n, "gyro_noise_dps", s.gyro_noise_dps, "sensor.");
    cx.opt(n, "time_start", s.time_start_s, "sensor.");
    cx.opt(n, "clock_offset", s.clock_offset_s, "sensor.");
    if (std::abs(s.clock_offset_s) > 1e6)
        cx.fail(n["clock_offset"], "sensor.clock_offset", "at most 1e6 s either way");
    if (n["clock_offset"] && s.time_start_s + s.clock_offset_s < 0)
        cx.fail(n["clock_offset"], "sensor.clock_offset", "time_start + clock_offset must be >= 0");
    cx.opt(n, "prod_sn", s.prod_sn, "sensor.");
    if (n["frame_id_start"]) {
        const double v = cx.num(n["frame_id_start"], "sensor.frame_id_start");
        if (v < 0 || v > 65535) cx.fail(n["frame_id_start"], "sensor.frame_id_start", "0..65535");
        s.frame_id_start = int(v);
    }
    if (n["init_id"]) {
        const double v = cx.num(n["init_id"], "sensor.init_id");
        if (v < 0 || v > 16777215) cx.fail(n["init_id"], "sensor.init_id", "24 bits");
        s.init_id = uint32_t(v);
    }
    static const char* kModes[] = {"512x10", "512x20", "1024x10", "1024x20", "2048x10"};
    if (std::find(std::begin(kModes), std::end(kModes), s.lidar_mode) == std::end(kModes))
        cx.fail(n["lidar_mode"], "sensor.lidar_mode",
                "'" + s.lidar_mode + "' (512x10, 512x20, 1024x10, 1024x20, 2048x10)");
    if (s.profile != "LEGACY" && s.profile != "RNG19_RFL8_SIG16_NIR16")
        cx.fail(n["profile"], "sensor.profile", "LEGACY or RNG19_RFL8_SIG16_NIR16");
    if (s.range_noise_m < 0) cx.fail(n["range_noise"], "sensor.range_noise", "must be >= 0");
    if (s.dropout < 0 || s.dropout >= 1) cx.fail(n["dropout"], "sensor.dropout", "0 <= p < 1");
    if (s.height <= 0) cx.fail(n["height"], "sensor.height", "must be > 0");
}

// `sensors:` several sensors of one site; sensors[0] is also `sensor`, so single-sensor code
// (pictures, summaries) keeps working. One rate for all: the site truth has one line per frame.
void parse_sensors(const Ctx& cx, const YAML::Node& root, Scenario& s) {
    const YAML::Node& list = root["sensors"];
    if (root["sensor"]) cx.fail(list, "sensors", "give either sensor or sensors, not both");
    if (!list.IsSequence() || list.size() == 0 || list.size() > 64)
        cx.fail(list, "sensors", "expected a list of 1..64 sensors");
    for (const auto& n : list) {
        SensorSpec spec;
        parse_sensor(cx, n, spec);
        if (spec.motion.any()) cx.fail(n["motion"], "sensors[].motion", "not with several sensors");
        for (const auto& other : s.sensors)
            if (other.prod_sn == spec.prod_sn)
                cx.fail(n["prod_sn"], "sensors[].prod_sn", "'" + spec.prod_sn + "' used twice");
        if (!s.sensors.empty() &&
            spec.lidar_mode.substr(spec.lidar_mode.find('x')) !=
                s.sensors[0].lidar_mode.substr(s.sensors[0].lidar_mode.find('x')))
            cx.fail(n["lidar_mode"], "sensors[].lidar_mode",
                    "all sensors need the same frame rate");
        s.sensors.push_back(spec);
    }
    s.sensor = s.sensors[0];
}

void check_inside(const Ctx& cx, const YAML::Node& n, const Scenario& s, const SensorSpec& sensor,
                  const std::string& field) {
    const auto& pos = sensor.position;
    if (pos[0] <= 0 || pos[1] <= 0 || pos[0] >= s.room.size[0] || pos[1] >= s.room.size[1] ||
        sensor.height >= s.room.height)
        cx.fail(n, field, "the sensor must be inside the room");
}

void parse_room(const Ctx& cx, const YAML::Node& n, RoomSpec& r) {
    cx.only(n, "room",
            {"size", "height", "wall_material", "floor_material", "ceiling_material", "doorways",
             "corridor_depth"});
    if (n["size"]) r.size = cx.p2(n["size"], "room.size");
    cx.opt(n, "height", r.height, "room.");
    cx.opt(n, "wall_material", r.wall_material, "room.");
    cx.opt(n, "floor_material", r.floor_material, "room.");
    cx.opt(n, "ceiling_material", r.ceiling_material, "room.");
    cx.opt(n, "corridor_depth", r.corridor_depth, "room.");
    if (r.size[0] <= 0 || r.size[1] <= 0) cx.fail(n["size"], "room.size", "must be > 0");
    cx.positive(n["height"], r.height, "room.height");
    if (n["doorways"]) {
        for (const auto& d : n["doorways"]) {
            cx.only(d, "room.doorways[]", {"wall", "at", "width", "height"});
            Doorway w;
            std::string wall;
            cx.opt(d, "wall", wall, "doorway.");
            const auto it = std::find_if(std::begin(kWalls), std::end(kWalls),
                                         [&](const WallName& k) { return wall == k.name; });
            if (it == std::end(kWalls))
                cx.fail(d["wall"], "doorway.wall", "south, north, west or east");
            w.wall = it->wall;
            cx.opt(d, "at", w.at, "doorway.");
            cx.opt(d, "width", w.width, "doorway.");
            cx.opt(d, "height", w.height, "doorway.");
            cx.positive(d["width"], w.width, "doorway.width");
            r.doorways.push_back(w);
        }
    }
}

void parse_material(const Ctx& cx, const std::string& name, const YAML::Node& n,
                    std::vector<Material>& table) {
    cx.only(n, "materials." + name, {"reflectivity", "dropout", "ambient"});
    int i = find_material(table, name);
    if (i < 0) {
        table.push_back(Material{name, 0.3, 0.0, 0.3});
        i = int(table.size()) - 1;
    }
    Material& m = table[size_t(i)];
    cx.opt(n, "reflectivity", m.reflectivity, "materials." + name + ".");
    cx.opt(n, "dropout", m.dropout, "materials." + name + ".");
    cx.opt(n, "ambient", m.ambient, "materials." + name + ".");
    if (m.reflectivity < 0 || m.reflectivity > 10)
        cx.fail(n["reflectivity"], "materials." + name + ".reflectivity", "0..10");
    if (m.dropout < 0 || m.dropout > 1)
        cx.fail(n["dropout"], "materials." + name + ".dropout", "0..1");
}

ObjectSpec parse_object(const Ctx& cx, const YAML::Node& n) {
    cx.only(n, "objects[]",
            {"name", "type", "at", "z", "size", "radius", "height", "yaw", "material"});
    ObjectSpec o;
    cx.opt(n, "name", o.name, "object.");
    cx.opt(n, "type", o.type, "object.");
    if (!n["at"]) cx.fail(n, "object.at", "missing");
    o.at = cx.p2(n["at"], "object.at");
    cx.opt(n, "z", o.z, "object.");
    cx.opt(n, "yaw", o.yaw_deg, "object.");
    cx.opt(n, "material", o.material, "object.");
    if (o.type == "box") {
        if (!n["size"] || !n["size"].IsSequence() || n["size"].size() != 3)
            cx.fail(n["size"] ? n["size"] : n, "object.size", "expected [length, width, height]");
        for (int i = 0; i < 3; ++i) {
            o.size[size_t(i)] = cx.num(n["size"][i], "object.size");
            cx.positive(n["size"], o.size[size_t(i)], "object.size");
        }
    } else if (o.type == "cylinder") {
        cx.opt(n, "radius", o.radius, "object.");
        double h = o.size[2];
        cx.opt(n, "height", h, "object.");
        o.size = {2 * o.radius, 2 * o.radius, h};
        cx.positive(n["radius"], o.radius, "object.radius");
        cx.positive(n["height"], h, "object.height");
    } else {
        cx.fail(n["type"], "object.type", "box or cylinder");
    }
    return o;
}

Action parse_action(const Ctx& cx, const YAML::Node& n) {
    if (!n.IsMap() || n.size() == 0) cx.fail(n, "script[]", "expected {action: value, ...}");
    Action a;
    a.line = n.Mark().line + 1;
    a.column = n.Mark().column + 1;
    const std::string key = n.begin()->first.as<std::string>();
    const YAML::Node v = n.begin()->second;
    const std::string f = "script." + key;
    auto params = [&](std::initializer_list<const char*> extra) {
        for (auto it = std::next(n.begin()); it != n.end(); ++it) {
            const std::string k = it->first.as<std::string>();
            bool ok = false;
            for (const char* e : extra) ok = ok || k == e;
            if (!ok) cx.fail(it->first, f + "." + k, "unknown parameter");
        }
    };
    if (key == "walk") {
        a.kind = ActionKind::Walk;
        a.path = cx.path(v, f);
        params({"speed"});
        cx.opt(n, "speed", a.speed, f + ".");
        cx.positive(n["speed"], a.speed, f + ".speed");
    } else if (key == "stand" || key == "crouch" || key == "jumping_jacks" || key == "sit") {
        a.kind = key == "stand"    ? ActionKind::Stand
                 : key == "crouch" ? ActionKind::Crouch
                 : key == "sit"    ? ActionKind::Sit
                                   : ActionKind::JumpingJacks;
        a.duration = cx.num(v, f);
        params({});
        cx.positive(v, a.duration, f);
    } else if (key == "turn") {
        a.kind = ActionKind::Turn;
        a.heading_deg = cx.num(v, f);
        params({});
    } else if (key == "jump") {
        a.kind = ActionKind::Jump;
        const double c = cx.num(v, f);
        if (c < 1 || c > 100) cx.fail(v, f, "jump count 1..100");
        a.count = int(c);
        params({});
    } else if (key == "stretch") {
        a.kind = ActionKind::Stretch;
        a.direction = cx.str(v, f);
        a.duration = 4.0;
        params({"duration"});
        cx.opt(n, "duration", a.duration, f + ".");
        cx.positive(n["duration"], a.duration, f + ".duration");
        const std::string& d = a.direction;
        if (d != "up" && d != "left" && d != "right" && d != "forward" && d != "back" && d != "all")
            cx.fail(v, f, "up, left, right, forward, back or all");
    } else if (key == "pick" || key == "place") {
        a.kind = key == "pick" ? ActionKind::Pick : ActionKind::Place;
        a.prop = cx.str(v, f);
        params({});
    } else if (key == "wait_until") {
        a.kind = ActionKind::WaitUntil;
        a.duration = cx.num(v, f);
        params({});
    } else {
        cx.fail(n.begin()->first, f,
                "unknown action (walk, stand, turn, crouch, jump, jumping_jacks, stretch, sit, "
                "pick, place, wait_until)");
    }
    return a;
}

PersonSpec parse_person(const Ctx& cx, const YAML::Node& n) {
    cx.only(n, "persons[]",
            {"id", "height", "build", "start", "heading", "appear", "vanish", "shirt", "trousers",
             "skin", "hair", "stripes", "script"});
    PersonSpec p;
    if (n["id"]) p.id = int(cx.num(n["id"], "person.id"));
    cx.opt(n, "height", p.height, "person.");
    cx.opt(n, "build", p.build, "person.");
    if (!n["start"]) cx.fail(n, "person.start", "missing");
    p.start = cx.p2(n["start"], "person.start");
    cx.opt(n, "heading", p.heading_deg, "person.");
    cx.opt(n, "appear", p.appear, "person.");
    cx.opt(n, "vanish", p.vanish, "person.");
    cx.opt(n, "shirt", p.shirt, "person.");
    cx.opt(n, "trousers", p.trousers, "person.");
    cx.opt(n, "skin", p.skin, "person.");
    cx.opt(n, "hair", p.hair, "person.");
    cx.opt(n, "stripes", p.stripes, "person.");
    if (p.id < 1 || p.id > 100) cx.fail(n["id"], "person.id", "1..100 (movers use 101+)");
    if (p.height < 1.0 || p.height > 2.3) cx.fail(n["height"], "person.height", "1.0..2.3 m");
    if (p.build < 0.5 || p.build > 2.0) cx.fail(n["build"], "person.build", "0.5..2.0");
    if (n["script"]) {
        if (!n["script"].IsSequence()) cx.fail(n["script"], "person.script", "expected a list");
        for (const auto& a : n["script"]) p.script.push_back(parse_action(cx, a));
    }
    return p;
}

MoverSpec parse_mover(const Ctx& cx, const YAML::Node& n) {
    cx.only(n, "movers[]",
            {"id", "kind", "path", "speed", "start_time", "material", "hinge", "width", "height",
             "closed", "open", "period"});
    MoverSpec m;
    if (n["id"]) m.id = int(cx.num(n["id"], "mover.id"));
    cx.opt(n, "kind", m.kind, "mover.");
    cx.opt(n, "speed", m.speed, "mover.");
    cx.opt(n, "start_time", m.start_time, "mover.");
    cx.opt(n, "material", m.material, "mover.");
    cx.opt(n, "width", m.width, "mover.");
    cx.opt(n, "height", m.door_height, "mover.");
    cx.opt(n, "closed", m.closed_deg, "mover.");
    cx.opt(n, "open", m.open_deg, "mover.");
    cx.opt(n, "period", m.period, "mover.");
    if (m.id <= 100) cx.fail(n["id"], "mover.id", "must be > 100 (persons use 1..100)");
    if (m.kind == "door") {
        if (!n["hinge"]) cx.fail(n, "mover.hinge", "missing for a door");
        m.hinge = cx.p2(n["hinge"], "mover.hinge");
        cx.positive(n["period"], m.period, "mover.period");
        if (!n["material"]) m.material = "door";
    } else if (m.kind == "cart" || m.kind == "chair") {
        if (!n["path"]) cx.fail(n, "mover.path", "missing");
        m.path = cx.path(n["path"], "mover.path");
        cx.positive(n["speed"], m.speed, "mover.speed");
        if (!n["material"]) m.material = m.kind == "chair" ? "plastic" : "metal";
    } else {
        cx.fail(n["kind"], "mover.kind", "cart, chair or door");
    }
    return m;
}

void check_material(const Ctx& cx, const Scenario& s, const YAML::Node& where,
                    const std::string& field, const std::string& name) {
    if (find_material(s.materials, name) < 0)
        cx.fail(where, field, "unknown material '" + name + "'");
}

}  // namespace

const char* to_string(Wall wall) {
    for (const WallName& k : kWalls)
        if (k.wall == wall) return k.name;
    return "?";
}

Scenario parse_scenario(const std::string& yaml_text, const std::string& source_name,
                        const std::string& base_dir) {
    Ctx cx{source_name};
    YAML::Node root;
    try {
        root = YAML::Load(yaml_text);
    } catch (const YAML::Exception& e) {
        throw ScenarioError(yaml::position(source_name, e.mark) + ": yaml: " + e.msg);
    }
    Scenario s;
    s.source = source_name;
    s.base_dir = base_dir;
    s.materials = default_materials();
    cx.only(root, "",
            {"name", "description", "duration", "sensor", "sensors", "room", "materials", "objects",
             "props", "persons", "movers"});
    cx.opt(root, "name", s.name, "");
    cx.opt(root, "description", s.description, "");
    cx.opt(root, "duration", s.duration, "");
    if (!(s.duration > 0 && s.duration <= 3600))
        cx.fail(root["duration"], "duration", "0 < seconds <= 3600");
    if (root["sensor"]) parse_sensor(cx, root["sensor"], s.sensor);
    if (root["sensors"]) parse_sensors(cx, root, s);
    if (root["room"]) parse_room(cx, root["room"], s.room);
    if (root["materials"]) {
        if (!root["materials"].IsMap()) cx.fail(root["materials"], "materials", "expected a map");
        for (const auto& kv : root["materials"])
            parse_material(cx, kv.first.as<std::string>(), kv.second, s.materials);
    }
    check_material(cx, s, root["room"], "room.wall_material", s.room.wall_material);
    check_material(cx, s, root["room"], "room.floor_material", s.room.floor_material);
    check_material(cx, s, root["room"], "room.ceiling_material", s.room.ceiling_material);
    for (const auto& n : root["objects"]) {
        s.objects.push_back(parse_object(cx, n));
        check_material(cx, s, n, "object.material", s.objects.back().material);
    }
    for (const auto& n : root["props"]) {
        cx.only(n, "props[]", {"name", "at", "size", "material"});
        PropSpec p;
        cx.opt(n, "name", p.name, "prop.");
        if (p.name.empty()) cx.fail(n, "prop.name", "missing");
        if (!n["at"]) cx.fail(n, "prop.at", "missing");
        p.at = cx.p2(n["at"], "prop.at");
        if (n["size"]) {
            if (!n["size"].IsSequence() || n["size"].size() != 3)
                cx.fail(n["size"], "prop.size", "expected [length, width, height]");
            for (int i = 0; i < 3; ++i) p.size[size_t(i)] = cx.num(n["size"][i], "prop.size");
        }
        cx.opt(n, "material", p.material, "prop.");
        check_material(cx, s, n, "prop.material", p.material);
        s.props.push_back(p);
    }
    for (const auto& n : root["persons"]) {
        s.persons.push_back(parse_person(cx, n));
        const PersonSpec& p = s.persons.back();
        for (const auto& m : {p.shirt, p.trousers, p.skin, p.hair})
            check_material(cx, s, n, "person.material", m);
        if (!p.stripes.empty()) check_material(cx, s, n, "person.stripes", p.stripes);
        for (const auto& q : s.persons)
            if (&q != &p && q.id == p.id) cx.fail(n["id"], "person.id", "duplicate id");
    }
    for (const auto& n : root["movers"]) {
        s.movers.push_back(parse_mover(cx, n));
        check_material(cx, s, n, "mover.material", s.movers.back().material);
        for (const auto& q : s.movers)
            if (&q != &s.movers.back() && q.id == s.movers.back().id)
                cx.fail(n["id"], "mover.id", "duplicate id");
    }
    if (s.materials.size() > 250) cx.fail(root["materials"], "materials", "at most 250");
    check_inside(cx, root["sensor"], s, s.sensor, "sensor.position");
    for (size_t i = 0; i < s.sensors.size(); ++i)
        check_inside(cx, root["sensors"][i], s, s.sensors[i],
                     "sensors[" + std::to_string(i) + "].position");
    return s;
}

Scenario load_scenario(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw ScenarioError(path + ": file: cannot be read");
    std::stringstream ss;
    ss << in.rdbuf();
    const auto parent = std::filesystem::path(path).parent_path();
    Scenario s = parse_scenario(ss.str(), path, parent.empty() ? "." : parent.string());
    if (s.name.empty()) s.name = std::filesystem::path(path).stem().string();
    return s;
}

}  // namespace persontrack::sim
