// Four float lanes of gcc/clang's vector extension (SSE2 on x86-64, NEON on arm64): element-wise
// IEEE operations, so a kernel written in lanes gives the same floats as its scalar loop.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace persontrack::perception::lanes {

typedef float Lanes __attribute__((vector_size(16)));
typedef int32_t Mask __attribute__((vector_size(16)));  // -1 where true, as comparisons give
constexpr size_t kLanes = 4;

// Unaligned loads and stores of any vector type V from/to plain arrays.
template <typename V, typename T>
inline V load(const T* p) {
    V v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

template <typename V, typename T>
inline void store(T* p, const V& v) {
    std::memcpy(p, &v, sizeof v);
}

inline Lanes load_lanes(const float* p) { return load<Lanes>(p); }
inline void store_lanes(float* p, const Lanes& v) { store(p, v); }

}  // namespace persontrack::perception::lanes
