// The "ouster" sensor model (issue 16): what a real Ouster makes of the ray-cast scene, fitted to
// the real captures in ../shared/ouster-samples (docs/simulator-realism.md): a range-response
// signal table, detection that fails as signal falls, noise that grows as signal falls, sub-ray
// footprints at depth edges (mixed ranges inside the gap, or lost), retro-reflector blooming,
// per-beam near-IR gain, min range 0.25 m.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "persontrack/ouster/lidar_scan.h"
#include "persontrack/sim/material.h"

namespace persontrack::sim {

// Per sensor family (OS0 / OS1 / OS2), each figure with where it was measured.
struct FamilyResponse {
    const char* family;
    double signal_scale;    // x the shared range-response table (signal per reflectivity unit)
    double far_exponent;    // beyond the table the return falls as 1/r^far_exponent
    double min_range_m;     // shortest range reported
    double divergence_deg;  // beam footprint width (FWHM)
};

// The family of a metadata prod_line ("OS-0-128" -> OS0, "OS-2-32-U0" -> OS2, else OS1).
const FamilyResponse& family_response(const std::string& prod_line);

// Expected signal (photons) per reflectivity unit at normal incidence at range r (metres).
double signal_per_reflectivity(const FamilyResponse& f, double range_m);
// 1-sigma range noise (metres) of a return with that signal at that range.
double range_sigma_m(double signal, double range_m);
// Probability the sensor reports a return of that expected signal.
double detection_probability(double signal);

// The noise-free cast of one frame, per pixel of the staggered image.
struct CastImage {
    int w = 0, h = 0;
    std::vector<float> t;           // metres along the ray, 0 = nothing hit (or no data)
    std::vector<float> cosi;        // cosine of the incidence angle
    std::vector<int16_t> material;  // index into the material table, -1 = nothing hit
    std::vector<uint8_t> measured;  // inside the azimuth window
    std::vector<int> pixel_shift;   // per row (destaggered column = column + shift)
    double column_spacing_deg = 0.35;
    double row_spacing_deg = 1.0;  // mean spacing of the beam table's elevations
};

// Fills scan.range/signal/reflectivity/near_ir from the cast; deterministic per seed.
void ouster_response(const CastImage& cast, const std::vector<Material>& materials,
                     const FamilyResponse& family, uint64_t seed, uint32_t max_range_mm,
                     ouster::LidarScan& scan);

}  // namespace persontrack::sim
