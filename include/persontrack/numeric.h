// Small numeric facts every layer shares, each defined once.
#pragma once

#include <algorithm>
#include <vector>

namespace persontrack {

// pi in the precision of the code using it (kPi<float> in float geometry, kPi<double> else).
template <typename T>
inline constexpr T kPi = T(3.141592653589793238462643383279502884L);

// Middle value of the samples, the mean of the two middle ones for an even count; 0 if none.
inline double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace persontrack
