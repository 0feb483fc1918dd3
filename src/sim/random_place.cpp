// The generator's places: room size, doorways, furniture, shelving, pillars, glass and the
// person-sized static things (coat stands, plants, signs) that must not become persons.
#include <algorithm>
#include <functional>
#include <string>

#include "random_draw.h"

namespace persontrack::sim::gen {
namespace {

struct Builder {
    Draw& d;
    Scenario& sc;
    std::vector<P2> keep_clear;  // just inside each doorway
    int serial = 0;

    double L() const { return sc.room.size[0]; }
    double W() const { return sc.room.size[1]; }
    std::string name(const char* stem) {
        return std::string(stem) + "-" + std::to_string(++serial);
    }

    // An axis-aligned box whose footprint (grown by `gap`) is on free floor and away from the
    // doorways; false when it does not fit there.
    bool fits(P2 c, double lx, double ly, double gap) const {
        if (c[0] - 0.5 * lx < 0.02 || c[1] - 0.5 * ly < 0.02 || c[0] + 0.5 * lx > L() - 0.02 ||
            c[1] + 0.5 * ly > W() - 0.02)
            return false;
        for (const P2& k : keep_clear)
            if (std::abs(k[0] - c[0]) < 0.5 * lx + 1.2 && std::abs(k[1] - c[1]) < 0.5 * ly + 1.2)
                return false;
        for (const ObjectSpec& o : sc.objects) {
            if (std::abs(o.at[0] - c[0]) < 0.5 * (lx + o.size[0]) + gap &&
                std::abs(o.at[1] - c[1]) < 0.5 * (ly + o.size[1]) + gap)
                return false;
        }
        return true;
    }
    bool box(const char* stem, P2 c, std::array<double, 3> size, const std::string& mat,
             double gap = 0.8) {
        c = {Draw::r3(c[0]), Draw::r3(c[1])};
        for (double& s : size) s = Draw::r3(s);
        if (!fits(c, size[0], size[1], gap)) return false;
        ObjectSpec o;
        o.name = name(stem);
        o.at = c;
        o.size = size;
        o.material = mat;
        sc.objects.push_back(o);
        return true;
    }
    bool cylinder(const char* stem, P2 c, double r, double h, const std::string& mat,
                  double gap = 0.8) {
        c = {Draw::r3(c[0]), Draw::r3(c[1])};
        r = Draw::r3(r);
        if (!fits(c, 2 * r, 2 * r, gap)) return false;
        ObjectSpec o;
        o.name = name(stem);
        o.type = "cylinder";
        o.at = c;
        o.radius = r;
        o.size = {2 * r, 2 * r, Draw::r3(h)};
        o.material = mat;
        sc.objects.push_back(o);
        return true;
    }
    P2 anywhere(double margin) {
        return {d.uniform(margin, L() - margin), d.uniform(margin, W() - margin)};
    }
    // A box with its long side against a random wall.
    bool against_wall(const char* stem, double len, double depth, double h,
                      const std::string& mat) {
        const int wall = d.integer(0, 3);
        const bool along_x = wall < 2;
        const double lx = along_x ? len : depth, ly = along_x ? depth : len;
        P2 c = anywhere(1.0);
        if (wall == 0) c[1] = 0.5 * ly + 0.03;
        if (wall == 1) c[1] = W() - 0.5 * ly - 0.03;
        if (wall == 2) c[0] = 0.5 * lx + 0.03;
        if (wall == 3) c[0] = L() - 0.5 * lx - 0.03;
        return box(stem, c, {lx, ly, h}, mat);
    }
    void repeat(int n, const std::function<bool()>& place_one) {
        for (int k = 0, tries = 0; k < n && tries < 20 * n; ++tries)
            if (place_one()) ++k;
    }
};

void doorways(Builder& b, int lo, int hi, double wmin, double wmax, double height) {
    const int n = b.d.integer(lo, hi);
    for (int k = 0, tries = 0; k < n && tries < 40; ++tries) {
        Doorway dw;
        dw.wall = Wall(b.d.integer(0, 3));
        const bool along_x = dw.wall == Wall::South || dw.wall == Wall::North;
        const double wall_len = along_x ? b.L() : b.W();
        dw.width = Draw::r3(b.d.uniform(wmin, std::min(wmax, wall_len - 2.2)));
        if (wall_len < dw.width + 2.2) continue;
        dw.at = Draw::r3(b.d.uniform(1.0 + 0.5 * dw.width, wall_len - 1.0 - 0.5 * dw.width));
        dw.height = Draw::r3(height);
        bool clash = false;
        for (const Doorway& o : b.sc.room.doorways)
            clash |= o.wall == dw.wall && std::abs(o.at - dw.at) < 0.5 * (o.width + dw.width) + 1;
        if (clash) continue;
        b.sc.room.doorways.push_back(dw);
        const double in = 0.8;
        b.keep_clear.push_back(dw.wall == Wall::South   ? P2{dw.at, in}
                               : dw.wall == Wall::North ? P2{dw.at, b.W() - in}
                               : dw.wall == Wall::West  ? P2{in, dw.at}
                                                        : P2{b.L() - in, dw.at});
        ++k;
    }
}

// Person-sized static things: the false positives a tracker must not confirm as persons.
void person_sized(Builder& b, int coat_stands, int plants, int signs) {
    Draw& d = b.d;
    b.repeat(coat_stands, [&] {
        return b.cylinder("coat-stand", b.anywhere(0.4), d.uniform(0.18, 0.3), d.uniform(1.65, 1.9),
                          d.chance(0.5) ? "wood" : "metal", 0.3);
    });
    b.repeat(plants, [&] {
        return b.cylinder("plant", b.anywhere(0.5), d.uniform(0.22, 0.45), d.uniform(1.0, 1.9),
                          "plastic", 0.3);
    });
    b.repeat(signs, [&] {
        return b.box("sign", b.anywhere(0.6),
                     {d.uniform(0.45, 0.7), d.uniform(0.05, 0.45), d.uniform(1.4, 1.9)},
                     d.chance(0.5) ? "plastic" : "metal", 0.5);
    });
}

void pillars(Builder& b, double spacing, double r) {
    const double x0 = b.d.uniform(2.0, spacing), y0 = b.d.uniform(2.0, spacing);
    for (double x = x0; x < b.L() - 1.5; x += spacing)
        for (double y = y0; y < b.W() - 1.5; y += spacing)
            b.cylinder("pillar", {x, y}, r, b.sc.room.height, "wall", 0.2);
}

// A thin pane of glass with high dropout: a partition or a facade along a wall.
void glass(Builder& b, bool facade) {
    Draw& d = b.d;
    if (facade) {
        const bool south = d.chance(0.5);
        const double len = b.L() - 0.2;
        b.box("glass-facade", {0.5 * b.L(), south ? 0.06 : b.W() - 0.06},
              {len, 0.04, b.sc.room.height - 0.05}, "glass_pane", 0.0);
        return;
    }
    const double len = d.uniform(1.5, std::min(5.0, 0.5 * std::max(b.L(), b.W())));
    const bool along_x = d.chance(0.5);
    b.repeat(1, [&] {
        return b.box("glass-partition", b.anywhere(1.5),
                     {along_x ? len : 0.04, along_x ? 0.04 : len, d.uniform(1.9, 2.4)},
                     "glass_pane");
    });
}

void office(Builder& b) {
    Draw& d = b.d;
    b.sc.room.size = {Draw::r3(d.uniform(7, 15)), Draw::r3(d.uniform(5, 10))};
    b.sc.room.height = Draw::r3(d.uniform(2.6, 3.2));
    doorways(b, 1, 2, 0.9, 1.2, 2.1);
    b.repeat(d.integer(2, 8), [&] {
        return d.chance(0.6) ? b.against_wall("desk", d.uniform(1.4, 1.8), d.uniform(0.7, 0.8),
                                              d.uniform(0.72, 0.76), "wood")
                             : b.box("desk", b.anywhere(1.5),
                                     {d.uniform(1.4, 1.8), d.uniform(0.7, 0.8), 0.74}, "wood");
    });
    b.repeat(d.integer(0, 3), [&] {
        return b.against_wall("cabinet", d.uniform(0.8, 1.2), 0.5, d.uniform(0.9, 1.3), "wood");
    });
    b.repeat(d.integer(0, 1),
             [&] { return b.against_wall("lockers", d.uniform(1.0, 2.0), 0.5, 1.9, "metal"); });
    b.repeat(d.integer(0, 2), [&] {
        return b.cylinder("pillar", b.anywhere(1.5), d.uniform(0.2, 0.3), b.sc.room.height, "wall");
    });
    if (d.chance(0.3)) glass(b, false);
    person_sized(b, d.integer(0, 2), d.integer(0, 3), d.integer(0, 1));
}

void hall(Builder& b) {
    Draw& d = b.d;
    b.sc.room.size = {Draw::r3(d.uniform(15, 35)), Draw::r3(d.uniform(12, 25))};
    b.sc.room.height = Draw::r3(d.uniform(4, 8));
    b.sc.room.floor_material = "floor";
    doorways(b, 1, 3, 1.2, 2.5, 2.4);
    if (d.chance(0.6)) pillars(b, d.uniform(6, 9), d.uniform(0.25, 0.4));
    b.repeat(d.integer(0, 6), [&] {
        return b.box("table", b.anywhere(2), {d.uniform(1.2, 2.0), d.uniform(0.7, 0.9), 0.75},
                     "wood");
    });
    if (d.chance(0.3)) glass(b, d.chance(0.5));
    person_sized(b, d.integer(0, 2), d.integer(0, 4), d.integer(0, 3));
}

void corridor(Builder& b) {
    Draw& d = b.d;
    b.sc.room.size = {Draw::r3(d.uniform(15, 40)), Draw::r3(d.uniform(2.4, 4.0))};
    b.sc.room.height = Draw::r3(d.uniform(2.6, 3.2));
    b.sc.room.floor_material = d.chance(0.5) ? "floor" : "carpet";
    doorways(b, 2, 4, 0.9, 1.4, 2.1);
    if (d.chance(0.3)) glass(b, true);
    person_sized(b, 0, d.integer(0, 3), d.integer(0, 2));
}

void lobby(Builder& b) {
    Draw& d = b.d;
    b.sc.room.size = {Draw::r3(d.uniform(10, 20)), Draw::r3(d.uniform(8, 16))};
    b.sc.room.height = Draw::r3(d.uniform(3, 6));
    b.sc.room.floor_material = "floor";
    doorways(b, 1, 3, 1.2, 2.4, 2.4);
    if (d.chance(0.8)) glass(b, true);
    b.repeat(1, [&] {
        return b.box("reception", b.anywhere(2.5), {d.uniform(2.5, 4), 0.8, 1.1}, "wood");
    });
    b.repeat(d.integer(0, 3), [&] {
        return b.box("sofa", b.anywhere(1.5), {2.0, 0.9, 0.8}, "leather");
    });
    b.repeat(d.integer(0, 4), [&] {
        return b.cylinder("pillar", b.anywhere(2), d.uniform(0.25, 0.4), b.sc.room.height, "wall");
    });
    person_sized(b, d.integer(0, 2), d.integer(1, 4), d.integer(0, 2));
}

// Rows of shelving along x with aisles between; `part` of the room's width is filled.
void shelf_rows(Builder& b, double len_lo, double len_hi, double depth, double h_lo, double h_hi,
                double aisle, double part, const std::string& mat) {
    Draw& d = b.d;
    const double y_end = b.W() * part;
    for (double y = d.uniform(1.5, 3.0); y + depth < y_end; y += depth + aisle) {
        for (double x = d.uniform(1.5, 3.0); x < b.L() - 2.0;) {
            const double len = std::min(d.uniform(len_lo, len_hi), b.L() - 1.5 - x);
            if (len < 1.0) break;
            b.box("shelf", {x + 0.5 * len, y + 0.5 * depth}, {len, depth, d.uniform(h_lo, h_hi)},
                  mat, 0.3);
            x += len + d.uniform(1.5, 3.0);
        }
    }
}

void shop_floor(Builder& b) {
    Draw& d = b.d;
    b.sc.room.size = {Draw::r3(d.uniform(12, 30)), Draw::r3(d.uniform(10, 20))};
    b.sc.room.height = Draw::r3(d.uniform(3, 4.5));
    b.sc.room.floor_material = "floor";
    doorways(b, 1, 2, 1.2, 2.4, 2.4);
    shelf_rows(b, 3, 8, d.uniform(0.5, 0.9), 1.4, 2.0, d.uniform(1.6, 2.5), 0.75, "metal");
    b.repeat(d.integer(0, 2),
             [&] { return b.against_wall("counter", d.uniform(2, 4), 0.7, 1.0, "wood"); });
    if (d.chance(0.4)) pillars(b, d.uniform(6, 9), 0.3);
    person_sized(b, 0, d.integer(0, 3), d.integer(1, 4));
}

void warehouse(Builder& b) {
    Draw& d = b.d;
    b.sc.room.size = {Draw::r3(d.uniform(30, random_limits::kMaxRoomLength)),
                      Draw::r3(d.uniform(20, random_limits::kMaxRoomWidth))};
    b.sc.room.height = Draw::r3(d.uniform(6, 10));
    b.sc.room.floor_material = "floor";
    doorways(b, 1, 3, 2.5, 4.0, 3.5);
    shelf_rows(b, 8, 20, d.uniform(1.0, 1.2), 2.5, 5.0, d.uniform(3.0, 4.0), d.uniform(0.3, 0.6),
               "metal");
    if (d.chance(0.7)) pillars(b, d.uniform(10, 14), 0.35);
    b.repeat(d.integer(3, 10), [&] {
        return b.box("pallet", b.anywhere(2), {1.2, 1.0, d.uniform(0.15, 1.5)},
                     d.chance(0.5) ? "wood" : "cardboard", 0.6);
    });
    person_sized(b, 0, 0, d.integer(0, 3));
}

}  // namespace

PlaceKind draw_place(Draw& d, Scenario& sc) {
    // Offices twice as often as each other place: the common case for an indoor tracker.
    static const std::vector<PlaceKind> kinds = {
        PlaceKind::Office, PlaceKind::Office,    PlaceKind::Hall,     PlaceKind::Corridor,
        PlaceKind::Lobby,  PlaceKind::ShopFloor, PlaceKind::Warehouse};
    const PlaceKind kind = d.pick(kinds);
    sc.materials.push_back({"glass_pane", 0.08, 0.85, 0.5});  // clear glass: most rays pass
    Builder b{d, sc, {}, 0};
    switch (kind) {
        case PlaceKind::Office:
            office(b);
            break;
        case PlaceKind::Hall:
            hall(b);
            break;
        case PlaceKind::Corridor:
            corridor(b);
            break;
        case PlaceKind::Lobby:
            lobby(b);
            break;
        case PlaceKind::ShopFloor:
            shop_floor(b);
            break;
        case PlaceKind::Warehouse:
            warehouse(b);
            break;
    }
    return kind;
}

}  // namespace persontrack::sim::gen

namespace persontrack::sim {

const char* to_string(PlaceKind k) {
    switch (k) {
        case PlaceKind::Office:
            return "office";
        case PlaceKind::Hall:
            return "hall";
        case PlaceKind::Corridor:
            return "corridor";
        case PlaceKind::Lobby:
            return "lobby";
        case PlaceKind::ShopFloor:
            return "shop-floor";
        case PlaceKind::Warehouse:
            return "warehouse";
    }
    return "?";
}

}  // namespace persontrack::sim
