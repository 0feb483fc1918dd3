// Surface materials: what a return off them looks like (reflectivity, dropout, ambient light).
#pragma once

#include <string>
#include <vector>

namespace persontrack::sim {

struct Material {
    std::string name;
    double reflectivity = 0.3;  // Lambertian albedo at 865 nm, 0..1 (>1 retro-reflective)
    double dropout = 0.0;       // extra probability of no return (dark, glossy, glass)
    double ambient = 0.3;       // near-IR brightness under office light, 0..1
};

// Built-in table: wall, floor, carpet, ceiling, wood, metal, glass, plastic, cardboard, skin,
// hair, cotton_light, cotton_dark, denim, leather, rubber, door, cotton_black, plastic_black,
// leather_black, retro_tape, retro_sign. Index 0 is "wall".
std::vector<Material> default_materials();

// Index of name in table, or -1.
int find_material(const std::vector<Material>& table, const std::string& name);

}  // namespace persontrack::sim
