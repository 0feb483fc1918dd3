// Background subtraction's per-scan pixel loops as they were before background_scan.cpp (git
// e46b444: detect_moving's first loop with BackgroundModel::is_background, the counting loop of
// BackgroundModel::retire_see_through, AdaptiveBackground::count_static), verbatim but for the
// arrays they are given: the reference test_background_scan compares the lanes with.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "persontrack/perception/background_cover.h"

namespace pt_previous {

using persontrack::perception::RangeSlot;

inline bool is_background(const RangeSlot* slots_, int p, float range) {
    const RangeSlot& s = slots_[size_t(p)];
    return (range >= s.lo[0] && range <= s.hi[0]) || (range >= s.lo[1] && range <= s.hi[1]);
}

inline void find_moving_pixels(const float* range_m, const RangeSlot* slots, size_t n,
                               float min_range, uint8_t* flags, std::vector<int>& pixels) {
    for (size_t px = 0; px < n; ++px) {
        const float r = range_m[px];
        if (r < min_range || is_background(slots, int(px), r)) continue;
        pixels.push_back(int(px));
        flags[px] = 1;
    }
}

// Also counted seen_ (pixels a voxel owns) every scan, which count_owned now does when the
// owners change.
inline void count_see_through(const float* range_m, const int32_t* owner_,
                              const float* owner_range_, size_t n, float see_through_margin,
                              uint16_t* through_, uint16_t* seen_) {
    for (size_t p = 0; p < n; ++p) {
        const int v = owner_[p];
        if (v < 0) continue;
        const float r = range_m[p];
        ++seen_[v];
        if (r == 0.f || r > owner_range_[p] + see_through_margin) ++through_[v];
    }
}

inline void count_static(const float* range_m, const uint8_t* moving, size_t n, float tol,
                         float* prev_range_, uint8_t* static_scans_) {
    for (size_t p = 0; p < n; ++p) {
        const float r = range_m[p];
        if (moving[p] && std::fabs(r - prev_range_[p]) <= tol)
            static_scans_[p] = uint8_t(std::min(255, static_scans_[p] + 1));
        else
            static_scans_[p] = 0;
        prev_range_[p] = r;
    }
}

}  // namespace pt_previous
