// Scenario YAML -> plain data, rejecting unknown keys and bad values with "file:line: field: why".
// Each section is one table of its keys (name -> how it is read); checks across keys follow it.
#include "persontrack/sim/scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <type_traits>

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
    std::array<double, 3> p3(const YAML::Node& n, const std::string& field) const {
        if (!n.IsSequence() || n.size() != 3) fail(n, field, "expected [length, width, height]");
        return {num(n[0], field), num(n[1], field), num(n[2], field)};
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
    void positive(const YAML::Node& n, double v, const std::string& field) const {
        if (!(v > 0)) fail(n, field, "must be > 0");
    }
};

// One key of a section: its name and how its value is read into the section's struct T.
template <class T>
struct Key {
    const char* name;
    void (*read)(const Ctx& cx, const YAML::Node& value, const std::string& field, T& out);
};

template <class>
struct MemberOf;
template <class C, class V>
struct MemberOf<V C::*> {
    using Class = C;
    using Value = V;
};

// A key read straight into a member, by the member's type.
template <auto M>
void into(const Ctx& cx, const YAML::Node& v, const std::string& field,
          typename MemberOf<decltype(M)>::Class& out) {
    using V = typename MemberOf<decltype(M)>::Value;
    if constexpr (std::is_same_v<V, double>)
        out.*M = cx.num(v, field);
    else if constexpr (std::is_same_v<V, std::string>)
        out.*M = cx.str(v, field);
    else if constexpr (std::is_same_v<V, P2>)
        out.*M = cx.p2(v, field);
    else if constexpr (std::is_same_v<V, std::array<double, 3>>)
        out.*M = cx.p3(v, field);
    else if constexpr (std::is_same_v<V, std::vector<P2>>)
        out.*M = cx.path(v, field);
    else if constexpr (std::is_same_v<V, int>)
        out.*M = int(cx.num(v, field));
    else
        static_assert(!sizeof(V), "no reader for this member type");
}

// Reads every key of mapping `n` by the table: `where` names the section in "unknown key"
// messages ("persons[]"), `prefix` starts each value's field name ("person.").
template <class T, size_t N>
void read_keys(const Ctx& cx, const YAML::Node& n, const std::string& where,
               const std::string& prefix, const Key<T> (&keys)[N], T& out) {
    if (!n.IsMap()) cx.fail(n, where, "expected a mapping");
    for (const auto& kv : n) {
        const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : "";
        const auto it = std::find_if(std::begin(keys), std::end(keys),
                                     [&](const Key<T>& key) { return k == key.name; });
        if (it == std::end(keys))
            cx.fail(kv.first, where.empty() ? k : where + "." + k, "unknown key");
        it->read(cx, kv.second, prefix + k, out);
    }
}

// A key read into a member and checked to be > 0.
template <auto M>
void positive_into(const Ctx& cx, const YAML::Node& v, const std::string& field,
                   typename MemberOf<decltype(M)>::Class& out) {
    into<M>(cx, v, field, out);
    cx.positive(v, out.*M, field);
}

template <class T>
void list_of(const Ctx& cx, const YAML::Node& v, const std::string& field, std::vector<T>& out,
             T (*parse)(const Ctx&, const YAML::Node&, const std::string&)) {
    if (!v.IsSequence()) cx.fail(v, field, "expected a list");
    for (const auto& item : v) out.push_back(parse(cx, item, field));
}

const Key<SensorTurn> kTurnKeys[] = {
    {"at", into<&SensorTurn::at>},         {"over", into<&SensorTurn::over>},
    {"yaw", into<&SensorTurn::yaw_deg>},   {"pitch", into<&SensorTurn::pitch_deg>},
    {"roll", into<&SensorTurn::roll_deg>},
};

SensorTurn parse_turn(const Ctx& cx, const YAML::Node& d, const std::string& field) {
    SensorTurn t;
    read_keys(cx, d, field + "[]", field + ".", kTurnKeys, t);
    if (!d["at"]) cx.fail(d, field + ".at", "missing");
    if (t.over < 0) cx.fail(d["over"], field + ".over", "must be >= 0");
    for (double a : {t.yaw_deg, t.pitch_deg, t.roll_deg})
        if (std::abs(a) > 90) cx.fail(d, field + ".yaw/pitch/roll", "-90..90 degrees");
    return t;
}

const Key<SensorVibration> kVibrationKeys[] = {
    {"amplitude", into<&SensorVibration::amplitude_deg>},
    {"frequency", into<&SensorVibration::frequency_hz>},
    {"from", into<&SensorVibration::from>},
    {"to", into<&SensorVibration::to>},
};

void parse_vibration(const Ctx& cx, const YAML::Node& v, const std::string& field,
                     SensorMotion& m) {
    SensorVibration& vb = m.vibration;
    read_keys(cx, v, field, field + ".", kVibrationKeys, vb);
    if (vb.amplitude_deg < 0 || vb.amplitude_deg > 10)
        cx.fail(v["amplitude"], field + ".amplitude", "0..10 degrees");
    if (!(vb.frequency_hz > 0 && vb.frequency_hz <= 200))
        cx.fail(v["frequency"], field + ".frequency", "0 < Hz <= 200");
    if (!(vb.to > vb.from)) cx.fail(v["to"] ? v["to"] : v, field + ".to", "must be > from");
}

const Key<SensorMotion> kMotionKeys[] = {
    {"turns", [](const Ctx& cx, const YAML::Node& v, const std::string& f,
                 SensorMotion& m) { list_of(cx, v, f, m.turns, parse_turn); }},
    {"vibration", parse_vibration},
};

const Key<SensorSpec> kSensorKeys[] = {
    {"metadata", into<&SensorSpec::metadata>},
    {"lidar_mode", into<&SensorSpec::lidar_mode>},
    {"profile", into<&SensorSpec::profile>},
    {"model",
     [](const Ctx& cx, const YAML::Node& v, const std::string& f, SensorSpec& s) {
         const std::string m = cx.str(v, f);
         if (m != "ideal" && m != "ouster") cx.fail(v, f, "ideal or ouster");
         s.model = m == "ouster" ? SensorModel::Ouster : SensorModel::Ideal;
     }},
    {"position", into<&SensorSpec::position>},
    {"height", into<&SensorSpec::height>},
    {"yaw", into<&SensorSpec::yaw_deg>},
    {"pitch", into<&SensorSpec::pitch_deg>},
    {"roll", into<&SensorSpec::roll_deg>},
    {"azimuth_window",
     [](const Ctx& cx, const YAML::Node& v, const std::string& f, SensorSpec& s) {
         const P2 w = cx.p2(v, f);
         if (w[0] < 0 || w[0] > 360 || w[1] < 0 || w[1] > 360 || w[0] == w[1])
             cx.fail(v, f, "[from, to] in degrees 0..360, from != to");
         s.azimuth_window = {w[0], w[1]};
     }},
    {"range_noise", into<&SensorSpec::range_noise_m>},
    {"min_range", into<&SensorSpec::min_range_m>},
    {"max_range", into<&SensorSpec::max_range_m>},
    {"dropout", into<&SensorSpec::dropout>},
    {"accel_noise_g", into<&SensorSpec::accel_noise_g>},
    {"gyro_noise_dps", into<&SensorSpec::gyro_noise_dps>},
    {"frame_id_start",
     [](const Ctx& cx, const YAML::Node& v, const std::string& f, SensorSpec& s) {
         const double x = cx.num(v, f);
         if (x < 0 || x > 65535) cx.fail(v, f, "0..65535");
         s.frame_id_start = int(x);
     }},
    {"time_start", into<&SensorSpec::time_start_s>},
    {"clock_offset", into<&SensorSpec::clock_offset_s>},
    {"init_id",
     [](const Ctx& cx, const YAML::Node& v, const std::string& f, SensorSpec& s) {
         const double x = cx.num(v, f);
         if (x < 0 || x > 16777215) cx.fail(v, f, "24 bits");
         s.init_id = uint32_t(x);
     }},
    {"prod_sn", into<&SensorSpec::prod_sn>},
    {"motion", [](const Ctx& cx, const YAML::Node& v, const std::string& f,
                  SensorSpec& s) { read_keys(cx, v, f, f + ".", kMotionKeys, s.motion); }},
};

constexpr const char* kModes[] = {"512x10", "512x20", "1024x10", "1024x20", "2048x10"};

void parse_sensor(const Ctx& cx, const YAML::Node& n, SensorSpec& s) {
    read_keys(cx, n, "sensor", "sensor.", kSensorKeys, s);
    if (std::abs(s.clock_offset_s) > 1e6)
        cx.fail(n["clock_offset"], "sensor.clock_offset", "at most 1e6 s either way");
    if (n["clock_offset"] && s.time_start_s + s.clock_offset_s < 0)
        cx.fail(n["clock_offset"], "sensor.clock_offset", "time_start + clock_offset must be >= 0");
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

const Key<Doorway> kDoorwayKeys[] = {
    {"wall",
     [](const Ctx& cx, const YAML::Node& v, const std::string& f, Doorway& w) {
         const std::string wall = cx.str(v, f);
         const auto it = std::find_if(std::begin(kWalls), std::end(kWalls),
                                      [&](const WallName& k) { return wall == k.name; });
         if (it == std::end(kWalls)) cx.fail(v, f, "south, north, west or east");
         w.wall = it->wall;
     }},
    {"at", into<&Doorway::at>},
    {"width", positive_into<&Doorway::width>},
    {"height", into<&Doorway::height>},
};

Doorway parse_doorway(const Ctx& cx, const YAML::Node& d, const std::string& field) {
    Doorway w;
    read_keys(cx, d, field + "[]", "doorway.", kDoorwayKeys, w);
    if (!d["wall"]) cx.fail(d, "doorway.wall", "missing (south, north, west or east)");
    return w;
}

const Key<RoomSpec> kRoomKeys[] = {
    {"size", into<&RoomSpec::size>},
    {"height", positive_into<&RoomSpec::height>},
    {"wall_material", into<&RoomSpec::wall_material>},
    {"floor_material", into<&RoomSpec::floor_material>},
    {"ceiling_material", into<&RoomSpec::ceiling_material>},
    {"doorways", [](const Ctx& cx, const YAML::Node& v, const std::string& f,
                    RoomSpec& r) { list_of(cx, v, f, r.doorways, parse_doorway); }},
    {"corridor_depth", into<&RoomSpec::corridor_depth>},
};

void parse_room(const Ctx& cx, const YAML::Node& n, RoomSpec& r) {
    read_keys(cx, n, "room", "room.", kRoomKeys, r);
    if (r.size[0] <= 0 || r.size[1] <= 0) cx.fail(n["size"], "room.size", "must be > 0");
}

const Key<Material> kMaterialKeys[] = {
    {"reflectivity", into<&Material::reflectivity>},
    {"dropout", into<&Material::dropout>},
    {"ambient", into<&Material::ambient>},
};

void parse_material(const Ctx& cx, const std::string& name, const YAML::Node& n,
                    std::vector<Material>& table) {
    int i = find_material(table, name);
    if (i < 0) {
        table.push_back(Material{name, 0.3, 0.0, 0.3});
        i = int(table.size()) - 1;
    }
    Material& m = table[size_t(i)];
    const std::string field = "materials." + name;
    read_keys(cx, n, field, field + ".", kMaterialKeys, m);
    if (m.reflectivity < 0 || m.reflectivity > 10)
        cx.fail(n["reflectivity"], field + ".reflectivity", "0..10");
    if (m.dropout < 0 || m.dropout > 1) cx.fail(n["dropout"], field + ".dropout", "0..1");
}

// A cylinder's `height` is its size's third value; box and cylinder keys are not mixed.
const Key<ObjectSpec> kObjectKeys[] = {
    {"name", into<&ObjectSpec::name>},
    {"type", into<&ObjectSpec::type>},
    {"at", into<&ObjectSpec::at>},
    {"z", into<&ObjectSpec::z>},
    {"size", into<&ObjectSpec::size>},
    {"radius", positive_into<&ObjectSpec::radius>},
    {"height", [](const Ctx& cx, const YAML::Node& v, const std::string& f,
                  ObjectSpec& o) { o.size[2] = cx.num(v, f); }},
    {"yaw", into<&ObjectSpec::yaw_deg>},
    {"material", into<&ObjectSpec::material>},
};

ObjectSpec parse_object(const Ctx& cx, const YAML::Node& n, const std::string&) {
    ObjectSpec o;
    read_keys(cx, n, "objects[]", "object.", kObjectKeys, o);
    if (!n["at"]) cx.fail(n, "object.at", "missing");
    if (o.type == "box") {
        if (!n["size"]) cx.fail(n, "object.size", "expected [length, width, height]");
        for (const char* k : {"radius", "height"})
            if (n[k]) cx.fail(n[k], std::string("object.") + k, "for a cylinder (a box has size)");
        for (double v : o.size) cx.positive(n["size"], v, "object.size");
    } else if (o.type == "cylinder") {
        if (n["size"])
            cx.fail(n["size"], "object.size", "for a box (a cylinder has radius, height)");
        o.size = {2 * o.radius, 2 * o.radius, o.size[2]};
        cx.positive(n["height"], o.size[2], "object.height");
    } else {
        cx.fail(n["type"], "object.type", "box or cylinder");
    }
    return o;
}

void action_path(const Ctx& cx, const YAML::Node& v, const std::string& f, Action& a) {
    a.path = cx.path(v, f);
}
void action_duration(const Ctx& cx, const YAML::Node& v, const std::string& f, Action& a) {
    a.duration = cx.num(v, f);
    cx.positive(v, a.duration, f);
}
void action_heading(const Ctx& cx, const YAML::Node& v, const std::string& f, Action& a) {
    a.heading_deg = cx.num(v, f);
}
void action_jump(const Ctx& cx, const YAML::Node& v, const std::string& f, Action& a) {
    const double c = cx.num(v, f);
    if (c < 1 || c > 100) cx.fail(v, f, "jump count 1..100");
    a.count = int(c);
}
void action_stretch(const Ctx& cx, const YAML::Node& v, const std::string& f, Action& a) {
    a.direction = cx.str(v, f);
    a.duration = 4.0;
    const std::string& d = a.direction;
    if (d != "up" && d != "left" && d != "right" && d != "forward" && d != "back" && d != "all")
        cx.fail(v, f, "up, left, right, forward, back or all");
}
void action_prop(const Ctx& cx, const YAML::Node& v, const std::string& f, Action& a) {
    a.prop = cx.str(v, f);
}
void action_time(const Ctx& cx, const YAML::Node& v, const std::string& f, Action& a) {
    a.duration = cx.num(v, f);
}

// A script step: `{action: value}` with at most one optional parameter beside it.
struct ActionRule {
    const char* name;
    ActionKind kind;
    void (*value)(const Ctx&, const YAML::Node&, const std::string&, Action&);
    Key<Action> param;  // name nullptr: none
};
const ActionRule kActions[] = {
    {"walk", ActionKind::Walk, action_path, {"speed", positive_into<&Action::speed>}},
    {"stand", ActionKind::Stand, action_duration, {}},
    {"turn", ActionKind::Turn, action_heading, {}},
    {"crouch", ActionKind::Crouch, action_duration, {}},
    {"jump", ActionKind::Jump, action_jump, {}},
    {"jumping_jacks", ActionKind::JumpingJacks, action_duration, {}},
    {"stretch",
     ActionKind::Stretch,
     action_stretch,
     {"duration", positive_into<&Action::duration>}},
    {"sit", ActionKind::Sit, action_duration, {}},
    {"pick", ActionKind::Pick, action_prop, {}},
    {"place", ActionKind::Place, action_prop, {}},
    {"wait_until", ActionKind::WaitUntil, action_time, {}},
};

std::string action_names() {
    std::string s;
    for (const ActionRule& r : kActions) s += (s.empty() ? "" : ", ") + std::string(r.name);
    return s;
}

Action parse_action(const Ctx& cx, const YAML::Node& n, const std::string&) {
    if (!n.IsMap() || n.size() == 0) cx.fail(n, "script[]", "expected {action: value, ...}");
    Action a;
    a.line = n.Mark().line + 1;
    a.column = n.Mark().column + 1;
    const std::string key = n.begin()->first.as<std::string>();
    const std::string f = "script." + key;
    const auto rule = std::find_if(std::begin(kActions), std::end(kActions),
                                   [&](const ActionRule& r) { return key == r.name; });
    if (rule == std::end(kActions))
        cx.fail(n.begin()->first, f, "unknown action (" + action_names() + ")");
    a.kind = rule->kind;
    rule->value(cx, n.begin()->second, f, a);
    for (auto it = std::next(n.begin()); it != n.end(); ++it) {
        const std::string k = it->first.IsScalar() ? it->first.Scalar() : "";
        if (!rule->param.name || k != rule->param.name)
            cx.fail(it->first, f + "." + k, "unknown parameter");
        rule->param.read(cx, it->second, f + "." + k, a);
    }
    return a;
}

const Key<PersonSpec> kPersonKeys[] = {
    {"id", into<&PersonSpec::id>},
    {"height", into<&PersonSpec::height>},
    {"build", into<&PersonSpec::build>},
    {"start", into<&PersonSpec::start>},
    {"heading", into<&PersonSpec::heading_deg>},
    {"appear", into<&PersonSpec::appear>},
    {"vanish", into<&PersonSpec::vanish>},
    {"shirt", into<&PersonSpec::shirt>},
    {"trousers", into<&PersonSpec::trousers>},
    {"skin", into<&PersonSpec::skin>},
    {"hair", into<&PersonSpec::hair>},
    {"stripes", into<&PersonSpec::stripes>},
    {"script", [](const Ctx& cx, const YAML::Node& v, const std::string& f,
                  PersonSpec& p) { list_of(cx, v, f, p.script, parse_action); }},
};

PersonSpec parse_person(const Ctx& cx, const YAML::Node& n, const std::string&) {
    PersonSpec p;
    read_keys(cx, n, "persons[]", "person.", kPersonKeys, p);
    if (!n["start"]) cx.fail(n, "person.start", "missing");
    if (p.id < 1 || p.id > 100) cx.fail(n["id"], "person.id", "1..100 (movers use 101+)");
    if (p.height < 1.0 || p.height > 2.3) cx.fail(n["height"], "person.height", "1.0..2.3 m");
    if (p.build < 0.5 || p.build > 2.0) cx.fail(n["build"], "person.build", "0.5..2.0");
    return p;
}

const Key<MoverSpec> kMoverKeys[] = {
    {"id", into<&MoverSpec::id>},
    {"kind", into<&MoverSpec::kind>},
    {"path", into<&MoverSpec::path>},
    {"speed", into<&MoverSpec::speed>},
    {"start_time", into<&MoverSpec::start_time>},
    {"material", into<&MoverSpec::material>},
    {"hinge", into<&MoverSpec::hinge>},
    {"width", into<&MoverSpec::width>},
    {"height", into<&MoverSpec::door_height>},
    {"closed", into<&MoverSpec::closed_deg>},
    {"open", into<&MoverSpec::open_deg>},
    {"period", into<&MoverSpec::period>},
};

MoverSpec parse_mover(const Ctx& cx, const YAML::Node& n, const std::string&) {
    MoverSpec m;
    read_keys(cx, n, "movers[]", "mover.", kMoverKeys, m);
    if (m.id <= 100) cx.fail(n["id"], "mover.id", "must be > 100 (persons use 1..100)");
    if (m.kind == "door") {
        if (!n["hinge"]) cx.fail(n, "mover.hinge", "missing for a door");
        cx.positive(n["period"], m.period, "mover.period");
        if (!n["material"]) m.material = "door";
    } else if (m.kind == "cart" || m.kind == "chair") {
        if (!n["path"]) cx.fail(n, "mover.path", "missing");
        cx.positive(n["speed"], m.speed, "mover.speed");
        if (!n["material"]) m.material = m.kind == "chair" ? "plastic" : "metal";
    } else {
        cx.fail(n["kind"], "mover.kind", "cart, chair or door");
    }
    return m;
}

const Key<PropSpec> kPropKeys[] = {
    {"name", into<&PropSpec::name>},
    {"at", into<&PropSpec::at>},
    {"size", into<&PropSpec::size>},
    {"material", into<&PropSpec::material>},
};

PropSpec parse_prop(const Ctx& cx, const YAML::Node& n, const std::string&) {
    PropSpec p;
    read_keys(cx, n, "props[]", "prop.", kPropKeys, p);
    if (p.name.empty()) cx.fail(n, "prop.name", "missing");
    if (!n["at"]) cx.fail(n, "prop.at", "missing");
    return p;
}

void check_material(const Ctx& cx, const Scenario& s, const YAML::Node& where,
                    const std::string& field, const std::string& name) {
    if (find_material(s.materials, name) < 0)
        cx.fail(where, field, "unknown material '" + name + "'");
}

// Objects, props, persons and movers, each checked against the materials and for unique ids.
void read_things(const Ctx& cx, const YAML::Node& root, Scenario& s) {
    if (root["objects"]) list_of(cx, root["objects"], "objects", s.objects, parse_object);
    if (root["props"]) list_of(cx, root["props"], "props", s.props, parse_prop);
    if (root["persons"]) list_of(cx, root["persons"], "persons", s.persons, parse_person);
    if (root["movers"]) list_of(cx, root["movers"], "movers", s.movers, parse_mover);
}

void check_materials(const Ctx& cx, const YAML::Node& root, Scenario& s) {
    check_material(cx, s, root["room"], "room.wall_material", s.room.wall_material);
    check_material(cx, s, root["room"], "room.floor_material", s.room.floor_material);
    check_material(cx, s, root["room"], "room.ceiling_material", s.room.ceiling_material);
    read_things(cx, root, s);
    for (size_t i = 0; i < s.objects.size(); ++i)
        check_material(cx, s, root["objects"][i], "object.material", s.objects[i].material);
    for (size_t i = 0; i < s.props.size(); ++i)
        check_material(cx, s, root["props"][i], "prop.material", s.props[i].material);
    for (size_t i = 0; i < s.persons.size(); ++i) {
        const PersonSpec& p = s.persons[i];
        const YAML::Node n = root["persons"][i];
        for (const auto& m : {p.shirt, p.trousers, p.skin, p.hair})
            check_material(cx, s, n, "person.material", m);
        if (!p.stripes.empty()) check_material(cx, s, n, "person.stripes", p.stripes);
        for (size_t j = 0; j < i; ++j)
            if (s.persons[j].id == p.id) cx.fail(n["id"], "person.id", "duplicate id");
    }
    for (size_t i = 0; i < s.movers.size(); ++i) {
        const YAML::Node n = root["movers"][i];
        check_material(cx, s, n, "mover.material", s.movers[i].material);
        for (size_t j = 0; j < i; ++j)
            if (s.movers[j].id == s.movers[i].id) cx.fail(n["id"], "mover.id", "duplicate id");
    }
    if (s.materials.size() > 250) cx.fail(root["materials"], "materials", "at most 250");
}

}  // namespace

const char* to_string(Wall wall) {
    for (const WallName& k : kWalls)
        if (k.wall == wall) return k.name;
    return "?";
}

// The top level: sections are read in this order (materials before their users), so its keys
// are a list of names rather than a table of readers.
constexpr std::initializer_list<const char*> kRootKeys = {
    "name",      "description", "duration", "sensor",  "sensors", "room",
    "materials", "objects",     "props",    "persons", "movers"};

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
    if (!root.IsMap()) cx.fail(root, "", "expected a mapping");
    const YAML::Node unknown = yaml::unknown_key(root, kRootKeys);
    if (unknown.IsDefined()) cx.fail(unknown, unknown.Scalar(), "unknown key");
    if (root["name"]) s.name = cx.str(root["name"], "name");
    if (root["description"]) s.description = cx.str(root["description"], "description");
    if (root["duration"]) s.duration = cx.num(root["duration"], "duration");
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
    check_materials(cx, root, s);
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
