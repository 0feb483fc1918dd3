// Background subtraction's per-scan pixel passes (background_scan.h), four pixels a step.
#include "persontrack/perception/background_scan.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#include <xmmintrin.h>
#endif

namespace persontrack::perception {

namespace {

// One pixel as the scalar loops decided (also the tails and builds without SSE2).
bool is_moving(float r, const RangeSlot& s, float min_range) {
    if (r < min_range) return false;
    return !((r >= s.lo[0] && r <= s.hi[0]) || (r >= s.lo[1] && r <= s.hi[1]));
}

bool seen_through(float r, float owned_range, float margin) {
    return r == 0.f || r > owned_range + margin;
}

uint8_t next_static(float r, bool moving, float prev, float tol, uint8_t scans) {
    return moving && std::fabs(r - prev) <= tol ? uint8_t(std::min(255, scans + 1)) : uint8_t(0);
}

#if defined(__SSE2__)
// Bit k set when pixel p + k is moving. The same comparisons as is_moving: ordered, so a NaN
// range is in no interval and not under min_range, as in the scalar test.
int moving_bits(const float* range, const RangeSlot* slots, size_t p, __m128 min_range) {
    static_assert(sizeof(RangeSlot) == 4 * sizeof(float), "a slot is lo[2], hi[2]");
    const __m128 r = _mm_loadu_ps(range + p);
    // One slot a row (lo[0], lo[1], hi[0], hi[1]), transposed: each of the four for 4 pixels.
    __m128 lo0 = _mm_loadu_ps(slots[p].lo), lo1 = _mm_loadu_ps(slots[p + 1].lo);
    __m128 hi0 = _mm_loadu_ps(slots[p + 2].lo), hi1 = _mm_loadu_ps(slots[p + 3].lo);
    _MM_TRANSPOSE4_PS(lo0, lo1, hi0, hi1);
    const __m128 in0 = _mm_and_ps(_mm_cmpge_ps(r, lo0), _mm_cmple_ps(r, hi0));
    const __m128 in1 = _mm_and_ps(_mm_cmpge_ps(r, lo1), _mm_cmple_ps(r, hi1));
    const __m128 kept = _mm_or_ps(_mm_or_ps(in0, in1), _mm_cmplt_ps(r, min_range));
    return _mm_movemask_ps(kept) ^ 0xF;
}
#endif

}  // namespace

void find_moving_pixels(const float* range, const RangeSlot* slots, size_t n, float min_range,
                        uint8_t* flags, std::vector<int>& pixels) {
    size_t p = 0;
#if defined(__SSE2__)
    const __m128 min4 = _mm_set1_ps(min_range);
    for (; p + 4 <= n; p += 4)
        for (int bits = moving_bits(range, slots, p, min4); bits != 0; bits &= bits - 1) {
            const size_t q = p + size_t(__builtin_ctz(unsigned(bits)));
            pixels.push_back(int(q));
            flags[q] = 1;
        }
#endif
    for (; p < n; ++p)
        if (is_moving(range[p], slots[p], min_range)) {
            pixels.push_back(int(p));
            flags[p] = 1;
        }
}

void count_see_through(const float* range, const int32_t* owner, const float* owner_range, size_t n,
                       float margin, uint16_t* through) {
    size_t p = 0;
#if defined(__SSE2__)
    const __m128 margin4 = _mm_set1_ps(margin), zero = _mm_setzero_ps();
    const __m128i none = _mm_set1_epi32(-1);
    for (; p + 4 <= n; p += 4) {
        const __m128 r = _mm_loadu_ps(range + p);
        const __m128 beyond = _mm_add_ps(_mm_loadu_ps(owner_range + p), margin4);
        const __m128 thru = _mm_or_ps(_mm_cmpeq_ps(r, zero), _mm_cmpgt_ps(r, beyond));
        const __m128i owned =
            _mm_cmpgt_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(owner + p)), none);
        for (int bits = _mm_movemask_ps(_mm_and_ps(thru, _mm_castsi128_ps(owned))); bits != 0;
             bits &= bits - 1)
            ++through[owner[p + size_t(__builtin_ctz(unsigned(bits)))]];
    }
#endif
    for (; p < n; ++p)
        if (owner[p] >= 0 && seen_through(range[p], owner_range[p], margin)) ++through[owner[p]];
}

void count_static_scans(const float* range, const uint8_t* moving, size_t n, float tol,
                        float* prev_range, uint8_t* static_scans) {
    size_t p = 0;
#if defined(__SSE2__)
    const __m128 tol4 = _mm_set1_ps(tol);
    const __m128 abs_mask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
    const __m128i zero = _mm_setzero_si128(), one = _mm_set1_epi8(1);
    for (; p + 16 <= n; p += 16) {
        __m128i near[4];  // per 4 pixels: |r - prev| <= tol, all ones
        for (int k = 0; k < 4; ++k) {
            const __m128 r = _mm_loadu_ps(range + p + 4 * k);
            const __m128 d = _mm_and_ps(_mm_sub_ps(r, _mm_loadu_ps(prev_range + p + 4 * k)),
                                        abs_mask);  // fabs: clears the sign bit only
            near[k] = _mm_castps_si128(_mm_cmple_ps(d, tol4));
            _mm_storeu_ps(prev_range + p + 4 * k, r);
        }
        // Packs keep 0 and -1 as they are: one byte a pixel, in pixel order.
        const __m128i near8 =
            _mm_packs_epi16(_mm_packs_epi32(near[0], near[1]), _mm_packs_epi32(near[2], near[3]));
        const __m128i mov = _mm_loadu_si128(reinterpret_cast<const __m128i*>(moving + p));
        const __m128i keep = _mm_andnot_si128(_mm_cmpeq_epi8(mov, zero), near8);
        __m128i* out = reinterpret_cast<__m128i*>(static_scans + p);
        _mm_storeu_si128(out, _mm_and_si128(_mm_adds_epu8(_mm_loadu_si128(out), one), keep));
    }
#endif
    for (; p < n; ++p) {
        static_scans[p] =
            next_static(range[p], moving[p] != 0, prev_range[p], tol, static_scans[p]);
        prev_range[p] = range[p];
    }
}

}  // namespace persontrack::perception
