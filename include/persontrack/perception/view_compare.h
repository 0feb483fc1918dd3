// View motion's per-pixel comparison (view_motion.h): each return of a scan against the reference
// view and the previous scan. Plain arrays in and out, four pixels at a time.
#pragma once

#include <cstddef>
#include <cstdint>

namespace persontrack::perception {

struct ViewCompareParams {
    float tolerance_m = 0.10f;  // changed: |a - b| > tolerance_m + tolerance_rel * max(a, b)
    float tolerance_rel = 0.02f;
    int absorb_scans = 50;  // a pixel changed but steady this long joins the reference
    bool moving = false;    // while the view moves the reference is kept as it is
};

struct ViewCompareCounts {
    int vs_ref = 0, n_ref = 0;    // returns changed vs the reference / compared with it
    int vs_prev = 0, n_prev = 0;  // the same vs the previous scan
};

// range: this scan's n ranges (0 or less: no return). ref and steady (scans changed vs ref yet
// steady) are updated, a pixel steady for absorb_scans joins ref; prev becomes range.
ViewCompareCounts compare_views(const float* range, float* ref, float* prev, uint16_t* steady,
                                size_t n, const ViewCompareParams& p);

}  // namespace persontrack::perception
