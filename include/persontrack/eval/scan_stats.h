// Scan statistics that tell a real sensor's scans from a clean simulation (issue 16): clustered
// dropouts, mixed pixels at depth steps, range noise by band and by signal, intensity levels.
// Pure functions over destaggered images, so a real capture and a simulated one are measured
// alike, and `persontrack scan-stats` prints them for any capture.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "persontrack/ouster/lidar_scan.h"
#include "persontrack/ouster/sensor_info.h"
#include "persontrack/ouster/xyz_lut.h"

namespace persontrack::eval {

// One scan destaggered (columns aligned in azimuth), row-major [row * w + col].
struct ScanImages {
    int w = 0, h = 0;
    std::vector<float> range_m;    // 0 = no return
    std::vector<uint16_t> signal;  // all 0 when the profile has no signal field
    std::vector<uint16_t> reflectivity;
    std::vector<uint16_t> near_ir;
    std::vector<float> xyz;         // 3 per pixel, metres, sensor frame
    std::vector<uint8_t> measured;  // per pixel: its column was measured (not lost, valid)
    bool has_signal = false;
    bool has_near_ir = false;
};

// Destaggers a decoded scan with the metadata's shifts; xyz from the LUT.
ScanImages make_scan_images(const ouster::LidarScan& scan, const ouster::SensorInfo& info,
                            const ouster::XYZLut& lut);

// Range bands of the dropout and noise measures, metres [lo, hi).
struct Band {
    double lo, hi;
};
const std::vector<Band>& range_bands();   // 0-4, 4-8, 8-12, 12-16, 16-32, 32-64
const std::vector<Band>& signal_bands();  // 10-40, 40-100, 100-300, 300-inf (photon counts)

// Counts and samples over any number of scans; finish() turns them into ScanStats.
struct ScanStatsAccumulator {
    uint64_t scans = 0, pixels = 0, no_return = 0;
    uint64_t small_holes = 0, small_holes_edge = 0, small_holes_dark = 0;
    uint64_t dark_surface = 0, dark_dropout = 0;
    std::vector<uint64_t> band_surface, band_dropout;  // per range_bands()
    uint64_t steps = 0, steps_floating = 0, steps_lost = 0;
    std::vector<std::vector<float>> band_noise;    // plane-fit rms (m) per range band
    std::vector<std::vector<float>> signal_noise;  // plane-fit rms (m) per signal band
    std::vector<float> refl_near, signal_near;     // valid pixels within 12 m
    std::vector<float> spr_2_3, spr_8_12;          // signal per reflectivity unit
    uint64_t valid = 0, retro = 0, retro_halo = 0, retro_halo_lost = 0;
    uint64_t no_return_signal = 0;  // no-return pixels with signal > 20
    std::vector<float> nir, nir_diff;
    std::vector<double> nir_stripe;  // per scan: row-median spread / median
    float min_range_m = 0;
    bool has_signal = false, has_near_ir = false;
};

void accumulate(const ScanImages& s, ScanStatsAccumulator& acc);

// NaN marks a figure without data (no signal field, no pixel in that band...).
struct ScanStats {
    uint64_t scans = 0, pixels = 0;
    double no_return = 0;              // fraction of measured pixels
    double small_holes = 0;            // no-return pixels in 4-connected clusters < 100 px
    double small_holes_edge = 0;       // of those: next to a depth edge (5x5)
    double small_holes_dark = 0;       // of those: their returning neighbours' median refl <= 10
    double dark_dropout = 0;           // no return between two returns off one refl <= 5 surface
    std::vector<double> band_dropout;  // the same on any surface, by range band
    double steps_floating = 0;  // depth steps (foreground < 12 m) with a pixel inside the gap
    double steps_lost = 0;      // ... with no return at the step
    std::vector<double> band_noise_mm;    // 25th percentile of 5x5 plane-fit rms, by band
    std::vector<double> signal_noise_mm;  // the same by signal band
    double refl_p5 = 0, refl_p50 = 0, refl_p95 = 0;  // within 12 m
    double retro = 0;                                // fraction of returns with reflectivity > 100
    double retro_blanking = 0;  // no return within +-3 rows of a retro-reflector pixel
    double signal_median = 0;   // within 12 m
    double signal_per_refl_2_3 = 0, signal_per_refl_8_12 = 0;  // medians
    double no_return_with_signal = 0;                          // of no-return pixels, signal > 20
    double nir_p5 = 0, nir_p95 = 0, nir_striping = 0, nir_pixel_noise = 0;
    double min_range_m = 0;
};

ScanStats finish(const ScanStatsAccumulator& acc);

// The figures as one table in print order, in display units (fractions as %, noise in mm):
// key (stable, for JSON and the realism test), label, value (NaN: no data).
struct StatRow {
    std::string key;
    std::string label;
    double value;
};
std::vector<StatRow> stat_rows(const ScanStats& s);

}  // namespace persontrack::eval
