// The scorer's assignment solver (perception::assign_hungarian, shared with the tracker) against
// known answers and against brute force on random matrices, including its gate.
#include <algorithm>
#include <catch2/catch.hpp>
#include <numeric>
#include <random>
#include <set>

#include "persontrack/perception/assignment.h"

using persontrack::perception::assign_hungarian;

namespace {
constexpr float kOpen = 1e6f;  // a gate nothing exceeds

double total(const std::vector<float>& cost, int cols, const std::vector<int>& a) {
    double s = 0;
    for (size_t r = 0; r < a.size(); ++r)
        if (a[r] >= 0) s += cost[r * cols + a[r]];
    return s;
}

// Minimum over every injective map of the smaller side into the larger one.
double brute_force(const std::vector<float>& cost, int rows, int cols) {
    const int n = std::min(rows, cols), m = std::max(rows, cols);
    std::vector<int> idx(m);
    std::iota(idx.begin(), idx.end(), 0);
    double best = 1e300;
    do {  // permutations of the larger side; the first n entries are the images
        double s = 0;
        for (int k = 0; k < n; ++k)
            s += rows <= cols ? cost[k * cols + idx[k]] : cost[idx[k] * cols + k];
        best = std::min(best, s);
    } while (std::next_permutation(idx.begin(), idx.end()));
    return best;
}
}  // namespace

TEST_CASE("assign_hungarian finds the textbook optimum where greedy does not") {
    // Greedy cheapest-first takes 0 (r1,c1), then 2 (r2,c2), then 4 (r0,c0) = 6; the optimum is
    // 1 + 2 + 2 = 5.
    const std::vector<float> c = {4, 1, 3,  //
                                  2, 0, 5,  //
                                  3, 2, 2};
    const auto a = assign_hungarian(c, 3, 3, kOpen);
    CHECK(a == std::vector<int>{1, 0, 2});
    CHECK(total(c, 3, a) == 5);
}

TEST_CASE("assign_hungarian handles rectangular, empty and gated problems") {
    const std::vector<float> wide = {5, 1, 9,  //
                                     1, 2, 9};
    CHECK(assign_hungarian(wide, 2, 3, kOpen) == std::vector<int>{1, 0});
    const std::vector<float> tall = {3, 0.5f, 2};
    CHECK(assign_hungarian(tall, 3, 1, kOpen) == std::vector<int>{-1, 0, -1});
    CHECK(assign_hungarian({}, 0, 4, kOpen).empty());
    CHECK(assign_hungarian({}, 2, 0, kOpen) == std::vector<int>{-1, -1});
    // Gate 1: row 0 can only take column 1, so row 1 must take column 0 (both matched) even
    // though row 1's own cheapest is column 1.
    const std::vector<float> gated = {9, 0.9f,  //
                                      0.8f, 0.1f};
    CHECK(assign_hungarian(gated, 2, 2, 1.0f) == std::vector<int>{1, 0});
    // Everything beyond the gate: nobody is assigned.
    CHECK(assign_hungarian({5, 6}, 1, 2, 1.0f) == std::vector<int>{-1});
}

TEST_CASE("assign_hungarian equals brute force on random matrices up to 6x6") {
    std::mt19937 rng(12345);  // fixed seed: deterministic, yet hundreds of different problems
    std::uniform_real_distribution<float> u(0.0f, 10.0f);
    for (int trial = 0; trial < 300; ++trial) {
        const int rows = 1 + trial % 6, cols = 1 + (trial / 6) % 6;
        std::vector<float> c(rows * cols);
        for (auto& v : c) v = (trial % 3 == 0) ? std::floor(u(rng)) : u(rng);  // ties too
        const auto a = assign_hungarian(c, rows, cols, kOpen);
        REQUIRE(a.size() == size_t(rows));
        std::set<int> used;
        int assigned = 0;
        for (int col : a) {
            if (col < 0) continue;
            REQUIRE(col < cols);
            REQUIRE(used.insert(col).second);  // no column twice
            ++assigned;
        }
        REQUIRE(assigned == std::min(rows, cols));
        REQUIRE(total(c, cols, a) == Approx(brute_force(c, rows, cols)).margin(1e-4));
    }
}
