// The per-pixel passes of background subtraction over every scan (thesis Alg. 2 and the model's
// upkeep): at 128x2048 each is a quarter of a million pixels a scan, so they test four pixels at
// once and touch per-pixel outputs only where a pixel is picked (moving, seen through).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "persontrack/perception/background_cover.h"

namespace persontrack::perception {

// Pixels whose return is at least min_range and inside neither of its slot's intervals, in
// order: appended to `pixels`, flags[p] set to 1 (other flags are left as they are).
void find_moving_pixels(const float* range, const RangeSlot* slots, size_t n, float min_range,
                        uint8_t* flags, std::vector<int>& pixels);

// Per background voxel, its pixels (owner[p] >= 0) the scan sees through: no return, or more
// than margin beyond the range it had (owner_range). Adds to through[owner[p]].
void count_see_through(const float* range, const int32_t* owner, const float* owner_range, size_t n,
                       float margin, uint16_t* through);

// Per pixel the scans a moving return stayed within tol of the last scan's range (saturating at
// 255, 0 for other pixels); prev_range becomes range.
void count_static_scans(const float* range, const uint8_t* moving, size_t n, float tol,
                        float* prev_range, uint8_t* static_scans);

}  // namespace persontrack::perception
