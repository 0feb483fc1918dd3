// The per-pixel work of the background model (thesis Alg. 2): a background voxel makes static
// the stretch of every pixel's ray that passes within rho of its centre. Creating the model at
// 128x2048 runs this over millions of pixels, so it walks contiguous row runs with everything
// per voxel hoisted out of the pixel loop.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "persontrack/perception/scan_geometry.h"

namespace persontrack::perception {

// Two disjoint range intervals of a pixel's ray (m); an interval is empty when lo > hi.
struct RangeSlot {
    float lo[2] = {1, 1}, hi[2] = {0, 0};
};

// One voxel's cover: its centre, its centre pixel (seed), and for a floor voxel of a levelled
// view the band (m) around its height its intervals are cut to (0: the whole sphere).
struct CoverVoxel {
    Eigen::Vector3f centre{0, 0, 0};
    int seed = 0;
    float slab_band = 0;
};

// Per-pixel unit rays of the destaggered image (structure of arrays, w * h each).
struct PixelRays {
    const float* x = nullptr;
    const float* y = nullptr;
    const float* z = nullptr;
};

// Adds the voxel's interval to every pixel of its angular window whose ray passes within rho
// of the centre (only to pixels with mark[p] != 0 when mark is given).
void cover_voxel(const ScanGeometry& geom, const PixelRays& rays, const CoverVoxel& v, float rho,
                 const uint8_t* mark, RangeSlot* slots);

}  // namespace persontrack::perception
