// The view-motion comparison in four lanes of gcc/clang's vector extension (SSE2 on x86-64, NEON
// on arm64): the same IEEE comparisons and the same order of operations as the pixel-by-pixel
// loop it replaced (tests/support/previous_view_compare.h), so every decision is the same.
#include "persontrack/perception/view_compare.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "persontrack/perception/lanes.h"

namespace persontrack::perception {

namespace {

using lanes::kLanes;
using lanes::Lanes;
using lanes::load;
using lanes::Mask;
using lanes::store;
typedef uint16_t Steady __attribute__((vector_size(8)));  // four steady counters

bool any(Mask m) {
#if defined(__SSE2__)
    return _mm_movemask_epi8(__m128i(m)) != 0;
#else
    return (m[0] | m[1] | m[2] | m[3]) != 0;
#endif
}

Lanes select(Mask m, Lanes a, Lanes b) {  // a where m, else b
    return Lanes((Mask(a) & m) | (Mask(b) & ~m));
}

// |a - b| > tolerance_m + tolerance_rel * std::max(a, b), lane by lane.
Mask changed(Lanes a, Lanes b, const ViewCompareParams& p) {
    const Lanes diff = Lanes(Mask(a - b) & 0x7fffffff);  // std::abs clears the sign bit
    const Lanes larger = select(a < b, b, a);            // std::max(a, b)
    return diff > p.tolerance_m + p.tolerance_rel * larger;
}

bool changed(float a, float b, const ViewCompareParams& p) {
    return std::abs(a - b) > p.tolerance_m + p.tolerance_rel * std::max(a, b);
}

// One pixel as the lanes do it (the tail of the image).
void compare_pixel(float r, float& ref, float& prev, uint16_t& steady, const ViewCompareParams& p,
                   ViewCompareCounts& c) {
    const float was = prev;
    prev = r;
    if (r <= 0) {
        steady = 0;
        return;
    }
    const bool step = was > 0 && changed(r, was, p);
    c.n_prev += was > 0;
    c.vs_prev += step;
    const bool off = ref <= 0 || changed(r, ref, p);
    c.n_ref += ref > 0;
    c.vs_ref += ref > 0 && off;
    steady = off && !step && !p.moving ? uint16_t(steady + 1) : uint16_t(0);
    if (steady >= p.absorb_scans) {
        ref = r;
        steady = 0;
    }
}

}  // namespace

ViewCompareCounts compare_views(const float* range, float* ref, float* prev, uint16_t* steady,
                                size_t n, const ViewCompareParams& p) {
    const Lanes zero = {0, 0, 0, 0};
    const Mask still = p.moving ? Mask{0, 0, 0, 0} : Mask{-1, -1, -1, -1};
    Mask vs_ref = {0, 0, 0, 0}, n_ref = vs_ref, vs_prev = vs_ref, n_prev = vs_ref;
    size_t i = 0;
    for (; i + kLanes <= n; i += kLanes) {
        const Lanes r = load<Lanes>(range + i), was = load<Lanes>(prev + i);
        const Lanes f = load<Lanes>(ref + i);
        const Mask has = ~(r <= zero);  // a NaN range is compared, as it was
        const Mask had_prev = was > zero, had_ref = f > zero;
        const Mask step = had_prev & changed(r, was, p);
        const Mask off = (f <= zero) | changed(r, f, p);
        n_prev -= has & had_prev;  // a true mask is -1
        vs_prev -= has & step;
        n_ref -= has & had_ref;
        vs_ref -= has & had_ref & off;
        const Mask count = __builtin_convertvector(load<Steady>(steady + i), Mask);
        Mask s = ((count + 1) & 0xffff) & (has & off & ~step & still);  // uint16_t(steady + 1)
        const Mask absorb = has & (s >= p.absorb_scans);
        s &= ~absorb;
        store(prev + i, r);
        // Most pixels keep their reference and a zero count: lines not written stay clean.
        if (any(absorb)) store(ref + i, select(absorb, r, f));
        if (any(s != count)) store(steady + i, __builtin_convertvector(s, Steady));
    }
    ViewCompareCounts c;
    for (size_t k = 0; k < kLanes; ++k) {
        c.vs_ref += vs_ref[k];
        c.n_ref += n_ref[k];
        c.vs_prev += vs_prev[k];
        c.n_prev += n_prev[k];
    }
    for (; i < n; ++i) compare_pixel(range[i], ref[i], prev[i], steady[i], p, c);
    return c;
}

}  // namespace persontrack::perception
