// Realistic clothing for generated scenes on the `ouster` model (issue 16): black cloth returns
// little light far away, and retro-reflective stripes saturate and bloom, as real sensors see.
#include "random_draw.h"

namespace persontrack::sim::gen {

void draw_realistic_clothing(Draw& d, Scenario& sc) {
    for (PersonSpec& p : sc.persons) {
        // Shares are guesses of an office/warehouse crowd: a third in a black top, a quarter in
        // black trousers, one in eight in a safety vest.
        if (d.chance(0.33)) p.shirt = "cotton_black";
        if (d.chance(0.25)) p.trousers = "cotton_black";
        if (d.chance(0.125)) p.stripes = "retro_tape";
    }
}

}  // namespace persontrack::sim::gen
