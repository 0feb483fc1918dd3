// Articulated person and mover geometry: solids for the ray caster plus their truth box.
#pragma once

#include <vector>

#include "persontrack/sim/geometry.h"
#include "persontrack/sim/motion.h"
#include "persontrack/sim/scenario.h"

namespace persontrack::sim {

// Oriented box in the room frame around what an object occupies (truth).
struct TruthBox {
    V3 centre = V3::Zero();
    double width = 0, length = 0, height = 0;  // across, along heading, vertical
    double heading = 0;
};

struct MaterialIds {  // indices of a person's materials in the scenario table
    int shirt = 0, trousers = 0, skin = 0, hair = 0, shoes = 0;
    int stripes = -1;  // safety-vest bands round the torso, -1 none
};

// Appends the solids of a person (legs, torso, arms, head; a held prop) to out and returns the
// box around them. floor_z is the floor in the room frame (0).
TruthBox add_person(const PersonSpec& spec, const BodyState& state, const MaterialIds& mats,
                    const PropSpec* held, int held_material, uint32_t owner,
                    std::vector<Primitive>& out);

// Carts, chairs and doors.
TruthBox add_mover(const MoverSpec& spec, const MoverState& state, int material, uint32_t owner,
                   std::vector<Primitive>& out);

}  // namespace persontrack::sim
