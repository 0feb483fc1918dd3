// Built-in materials: NIR albedo of common office surfaces and clothing (rough literature values).
#include "persontrack/sim/material.h"

namespace persontrack::sim {

std::vector<Material> default_materials() {
    return {
        {"wall", 0.75, 0.0, 0.35},   // painted plaster
        {"floor", 0.35, 0.0, 0.25},  // vinyl
        {"carpet", 0.18, 0.0, 0.15},
        {"ceiling", 0.80, 0.0, 0.60},  // lit ceiling tiles
        {"wood", 0.45, 0.0, 0.30},
        {"metal", 0.50, 0.03, 0.30},  // painted steel lockers, some glare dropouts
        {"glass", 0.08, 0.60, 0.50},
        {"plastic", 0.30, 0.01, 0.20},
        {"cardboard", 0.55, 0.0, 0.35},
        {"skin", 0.50, 0.0, 0.30},
        {"hair", 0.25, 0.02, 0.15},
        {"cotton_light", 0.70, 0.0, 0.35},
        {"cotton_dark", 0.35, 0.0, 0.15},
        {"denim", 0.30, 0.0, 0.15},
        {"leather", 0.15, 0.05, 0.10},
        {"rubber", 0.06, 0.10, 0.05},
        {"door", 0.50, 0.0, 0.30},
        // Dark and retro-reflective surfaces of the real captures (docs/simulator-realism.md):
        // reflectivity 1-5 is common there (5th percentile within 12 m), > 100 on 0.4-1.1 %.
        {"cotton_black", 0.03, 0.0, 0.08},   // black clothing
        {"plastic_black", 0.02, 0.0, 0.06},  // black office chairs, monitors
        {"leather_black", 0.04, 0.02, 0.06},
        {"retro_tape", 3.0, 0.0, 0.40},  // safety-vest stripes (reads ~140)
        {"retro_sign", 2.0, 0.0, 0.40},  // exit signs, number plates (reads ~120)
    };
}

int find_material(const std::vector<Material>& table, const std::string& name) {
    for (size_t i = 0; i < table.size(); ++i)
        if (table[i].name == name) return int(i);
    return -1;
}

}  // namespace persontrack::sim
