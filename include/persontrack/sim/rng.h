// Deterministic random numbers (SplitMix64), identical on every platform and library version.
#pragma once

#include <cmath>
#include <cstdint>

namespace persontrack::sim {

inline uint64_t splitmix64(uint64_t& s) {
    uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

// One independent stream per (seed, index, purpose), so frames can be made in any order.
inline uint64_t mix_seed(uint64_t seed, uint64_t index, uint64_t stream) {
    uint64_t s = seed;
    uint64_t a = splitmix64(s) ^ (index * 0xD1B54A32D192ED03ull);
    a = splitmix64(a) ^ (stream * 0xABC98388FB8FAC03ull);
    return splitmix64(a);
}

class Rng {
public:
    explicit Rng(uint64_t seed) : s_(seed) {}
    uint64_t next() { return splitmix64(s_); }
    double uniform() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
    double normal() {  // Box-Muller, pairs cached
        if (has_) {
            has_ = false;
            return cached_;
        }
        const double u1 = 1.0 - uniform(), u2 = uniform();
        const double r = std::sqrt(-2.0 * std::log(u1)), a = 6.283185307179586 * u2;
        cached_ = r * std::sin(a);
        has_ = true;
        return r * std::cos(a);
    }

private:
    uint64_t s_;
    double cached_ = 0;
    bool has_ = false;
};

}  // namespace persontrack::sim
