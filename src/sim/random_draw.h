// Private to the scene generator (random_*.cpp): draws and the free floor space they share.
#pragma once

#include <cmath>
#include <vector>

#include "persontrack/sim/random_scenario.h"
#include "persontrack/sim/rng.h"

namespace persontrack::sim::gen {

struct Draw {
    Rng rng;
    explicit Draw(uint64_t seed) : rng(seed) {}
    double uniform(double lo, double hi) { return lo + (hi - lo) * rng.uniform(); }
    int integer(int lo, int hi) {  // [lo, hi]
        return lo + int(rng.uniform() * double(hi - lo + 1));
    }
    bool chance(double p) { return rng.uniform() < p; }
    double normal(double mean, double sd, double lo, double hi) {
        const double v = mean + sd * rng.normal();
        return v < lo ? lo : (v > hi ? hi : v);
    }
    template <class T>
    const T& pick(const std::vector<T>& v) {
        return v[size_t(integer(0, int(v.size()) - 1))];
    }
    // Rounded to the 3 decimals the YAML keeps, so the file and the drawn scene agree.
    static double r3(double v) { return std::round(v * 1000.0) / 1000.0; }
};

// Floor cells (0.2 m) a person's centre may not enter: furniture footprints grown by a body's
// half-width, the walls' margin, the sensor's stand.
class FreeSpace {
public:
    FreeSpace(double length, double width);
    void block_box(P2 centre, double lx, double ly, double margin);  // axis-aligned
    void block_disc(P2 centre, double radius);
    bool free(P2 p) const;
    bool segment_free(P2 a, P2 b) const;
    bool random_free(Draw& d, P2& out, int tries = 60) const;
    double length() const { return L_; }
    double width() const { return W_; }

private:
    double L_, W_;
    int nx_, ny_;
    std::vector<char> blocked_;
    static constexpr double kCell = 0.2;
};

constexpr double kBodyMargin = 0.4;  // m from a person's centre to furniture or a wall

// random_place.cpp: room, doorways, furniture, static person-sized things, glass.
PlaceKind draw_place(Draw& d, Scenario& sc);
// random_mount.cpp: sensor model, mode, profile and mount; blocks its stand in `space`.
void draw_sensor(Draw& d, Scenario& sc, FreeSpace& space, RandomFacts& facts);
// random_people.cpp: persons with their behaviours, and movers.
void draw_persons(Draw& d, Scenario& sc, const FreeSpace& space, RandomFacts& facts,
                  Traffic traffic);
void draw_movers(Draw& d, Scenario& sc, const FreeSpace& space);
// random_clothing.cpp: black clothes and safety-vest stripes on some of the drawn persons.
void draw_realistic_clothing(Draw& d, Scenario& sc);

// Footprints of the scene's objects blocked in a fresh FreeSpace of the room.
FreeSpace free_space_of(const Scenario& sc);

}  // namespace persontrack::sim::gen
