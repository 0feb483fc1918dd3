// Mixed pixels ("veil points"): at a depth edge a lidar footprint straddles the near and the far
// surface and may report a range inside the gap, a point floating between the two that chains a
// person to the wall behind and, at start-up, puts background into open space.
#pragma once

#include "persontrack/perception/params.h"
#include "persontrack/perception/scan_points.h"

namespace persontrack::perception {

// True if pixel p lies alone in the gap of a depth step along its row: both neighbours are more
// than the step away, on opposite sides of it, and each continues on its own surface (a grazing
// wall, whose ranges grow steadily pixel by pixel, is no edge). Along the row only: columns are
// 4-8 times closer than beams, so most straddling footprints are there, while a surface one beam
// high between two others (a head above a partition) is real far more often.
bool is_mixed_pixel(const ScanPoints& scan, int p, const MixedPixelParams& params);

// Copies `in` to `out` with every mixed pixel set to no return; returns how many were dropped.
int drop_mixed_pixels(const ScanPoints& in, const MixedPixelParams& params, ScanPoints& out);

}  // namespace persontrack::perception
