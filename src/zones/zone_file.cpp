// The zones file (docs/zones.md): YAML with hysteresis_m and a list of named zones, checked with
// yaml-cpp marks so every problem names its line.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "persontrack/yaml_read.h"
#include "persontrack/zones/zones.h"

namespace persontrack::zones {
namespace {

struct Where {
    const std::string& source;
    std::string key;
    YAML::Mark mark;
    [[noreturn]] void fail(const std::string& what) const {
        throw ZoneFileError(yaml::position(source, mark) + ": " + key + ": " + what);
    }
    Where at(const std::string& sub, const YAML::Node& n) const {
        return {source, key + sub, n.Mark().line >= 0 ? n.Mark() : mark};
    }
};

double number(const YAML::Node& n, const Where& w) {
    const std::optional<double> v = yaml::finite_number(n);
    if (!v) w.fail("expected a number, got " + yaml::shown(n));
    return *v;
}

std::vector<Point2> points(const YAML::Node& n, const Where& w, size_t at_least) {
    if (!n.IsSequence()) w.fail("expected a list of [x, y] points (metres, site frame)");
    std::vector<Point2> out;
    for (size_t i = 0; i < n.size(); ++i) {
        const Where pw = w.at("[" + std::to_string(i) + "]", n[i]);
        if (!n[i].IsSequence() || n[i].size() != 2) pw.fail("expected [x, y]");
        out.push_back({number(n[i][0], pw), number(n[i][1], pw)});
    }
    if (out.size() < at_least)
        w.fail("needs at least " + std::to_string(at_least) + " points, got " +
               std::to_string(out.size()));
    return out;
}

double area(const std::vector<Point2>& p) {
    double a = 0;
    for (size_t i = 0, j = p.size() - 1; i < p.size(); j = i++)
        a += (p[j].x - p[i].x) * (p[j].y + p[i].y);
    return std::abs(a) / 2;
}

ZoneKind kind_of(const YAML::Node& n, const Where& w) {
    const std::string k = n.IsScalar() ? n.Scalar() : "";
    if (k == "count") return ZoneKind::Count;
    if (k == "line") return ZoneKind::Line;
    if (k == "exclude") return ZoneKind::Exclude;
    w.fail("unknown kind '" + k + "' (expected count, line or exclude)");
}

void height_band(Zone& z, const YAML::Node& n, const Where& w) {
    if (!n.IsSequence() || n.size() != 2) w.fail("expected [z_min, z_max] (metres, site frame)");
    z.z_min = number(n[0], w);
    z.z_max = number(n[1], w);
    if (z.z_min >= z.z_max) w.fail("z_min must be below z_max");
}

Zone zone_of(const YAML::Node& n, const Where& w) {
    if (!n.IsMap()) w.fail("expected a mapping with name, kind and polygon or line");
    Zone z;
    bool has_kind = false;
    YAML::Node shape;
    std::string shape_key;
    for (const auto& kv : n) {
        const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "";
        const Where kw = w.at("." + key, kv.second);
        if (key == "name") {
            z.name = kv.second.IsScalar() ? kv.second.Scalar() : "";
            if (z.name.empty()) kw.fail("expected a name");
        } else if (key == "kind") {
            z.kind = kind_of(kv.second, kw);
            has_kind = true;
        } else if (key == "polygon" || key == "line") {
            shape = kv.second;
            shape_key = key;
        } else if (key == "height") {
            height_band(z, kv.second, kw);
        } else {
            w.at("", kv.first)
                .fail("unknown key '" + key + "' (name, kind, polygon, line, height)");
        }
    }
    if (z.name.empty()) w.fail("missing name");
    if (!has_kind) w.fail("missing kind (count, line or exclude)");
    const std::string want = z.kind == ZoneKind::Line ? "line" : "polygon";
    if (shape_key != want) w.fail(std::string(to_string(z.kind)) + " zone needs '" + want + "'");
    const Where sw = w.at("." + want, shape);
    z.points = points(shape, sw, z.kind == ZoneKind::Line ? 2 : 3);
    if (z.kind != ZoneKind::Line && area(z.points) < 1e-6) sw.fail("the polygon has no area");
    return z;
}

}  // namespace

ZoneSet parse_zones(const std::string& text, const std::string& source) {
    ZoneSet set;
    set.source = source;
    YAML::Node root;
    try {
        root = YAML::Load(text);
    } catch (const YAML::ParserException& e) {
        Where{source, "(file)", e.mark}.fail("invalid YAML: " + e.msg);
    }
    const Where top{source, "(top level)", root.Mark()};
    if (!root.IsMap()) top.fail("expected a mapping with 'zones:' (and 'hysteresis_m:')");
    std::set<std::string> names;
    for (const auto& kv : root) {
        const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "";
        if (key == "hysteresis_m") {
            set.hysteresis_m = number(kv.second, Where{source, key, kv.second.Mark()});
            if (set.hysteresis_m < 0 || set.hysteresis_m > 5)
                Where{source, key, kv.second.Mark()}.fail("must be between 0 and 5 m");
        } else if (key == "zones") {
            if (!kv.second.IsSequence())
                Where{source, key, kv.second.Mark()}.fail("expected a list");
            for (size_t i = 0; i < kv.second.size(); ++i) {
                const Where zw{source, "zones[" + std::to_string(i) + "]", kv.second[i].Mark()};
                Zone z = zone_of(kv.second[i], zw);
                if (!names.insert(z.name).second) zw.fail("a second zone named '" + z.name + "'");
                set.zones.push_back(std::move(z));
            }
        } else {
            Where{source, key, kv.first.Mark()}.fail("unknown key (zones, hysteresis_m)");
        }
    }
    return set;
}

ZoneSet load_zones(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ZoneFileError(path + ": cannot read zones file");
    std::ostringstream text;
    text << in.rdbuf();
    return parse_zones(text.str(), path);
}

}  // namespace persontrack::zones
