// View motion's per-pixel comparison as it was before view_compare.cpp (git f1b5f44,
// ViewMotion::compare and ViewMotion::changed, verbatim but for the arrays it is given, and the
// `prev_ = range` that ViewMotion::update did after it): the reference the test compares the
// lanes with, and bench_view_motion's baseline run in the same process.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "persontrack/perception/view_compare.h"

namespace pt_previous {

using persontrack::perception::ViewCompareCounts;
using persontrack::perception::ViewCompareParams;

inline bool changed(const ViewCompareParams& p_, float a, float b) {
    return std::abs(a - b) > p_.tolerance_m + p_.tolerance_rel * std::max(a, b);
}

inline ViewCompareCounts compare_views(const float* range, float* ref_, float* prev_,
                                       uint16_t* steady_, size_t n, const ViewCompareParams& p_) {
    int vs_ref = 0, n_ref = 0, vs_prev = 0, n_prev = 0;
    const bool moving_ = p_.moving;
    for (size_t i = 0; i < n; ++i) {
        const float r = range[i];
        if (r <= 0) {
            steady_[i] = 0;
            continue;
        }
        const bool step = prev_[i] > 0 && changed(p_, r, prev_[i]);
        n_prev += prev_[i] > 0;
        vs_prev += step;
        const bool off = ref_[i] <= 0 || changed(p_, r, ref_[i]);
        n_ref += ref_[i] > 0;
        vs_ref += ref_[i] > 0 && off;
        steady_[i] = off && !step && !moving_ ? uint16_t(steady_[i] + 1) : uint16_t(0);
        if (steady_[i] >= p_.absorb_scans) {
            ref_[i] = r;
            steady_[i] = 0;
        }
    }
    std::copy(range, range + n, prev_);  // ViewMotion::update's `prev_ = range`
    return {vs_ref, n_ref, vs_prev, n_prev};
}

}  // namespace pt_previous
