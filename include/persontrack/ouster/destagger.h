// Staggered (as measured) <-> destaggered (columns aligned in azimuth) image conversion.
#pragma once

#include <vector>

namespace persontrack::ouster {

// out[r][(c + shift[r]) % w] = in[r][c]  (the SDK's destagger)
template <typename T>
void destagger(const T* in, int h, int w, const std::vector<int>& shift, T* out) {
    for (int r = 0; r < h; ++r) {
        const int s = ((shift[r] % w) + w) % w;
        for (int c = 0; c < w; ++c) out[r * w + (c + s) % w] = in[r * w + c];
    }
}

// The inverse: out[r][c] = in[r][(c + shift[r]) % w]
template <typename T>
void stagger(const T* in, int h, int w, const std::vector<int>& shift, T* out) {
    for (int r = 0; r < h; ++r) {
        const int s = ((shift[r] % w) + w) % w;
        for (int c = 0; c < w; ++c) out[r * w + c] = in[r * w + (c + s) % w];
    }
}

template <typename T>
std::vector<T> destaggered(const std::vector<T>& in, int h, int w, const std::vector<int>& shift) {
    std::vector<T> out(in.size());
    destagger(in.data(), h, w, shift, out.data());
    return out;
}

}  // namespace persontrack::ouster
