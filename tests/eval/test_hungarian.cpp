// The assignment solver against known answers and against brute force on random matrices.
#include <algorithm>
#include <catch2/catch.hpp>
#include <numeric>
#include <random>
#include <set>

#include "persontrack/eval/hungarian.h"

using persontrack::eval::solve_assignment;

namespace {
double total(const std::vector<double>& cost, int cols, const std::vector<int>& a) {
    double s = 0;
    for (size_t r = 0; r < a.size(); ++r)
        if (a[r] >= 0) s += cost[r * cols + a[r]];
    return s;
}

// Minimum over every injective map of the smaller side into the larger one.
double brute_force(const std::vector<double>& cost, int rows, int cols) {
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

TEST_CASE("solve_assignment finds the textbook optimum") {
    // Greedy row-by-row would take 1 then 2 then 5 = 8; the optimum is 2 + 1 + 2 = 5.
    const std::vector<double> c = {4, 1, 3,  //
                                   2, 0, 5,  //
                                   3, 2, 2};
    const auto a = solve_assignment(c, 3, 3);
    CHECK(a == std::vector<int>{1, 0, 2});
    CHECK(total(c, 3, a) == 5);
}

TEST_CASE("solve_assignment handles rectangular and empty problems") {
    // 2 rows, 3 cols: each row gets a distinct column.
    const std::vector<double> wide = {5, 1, 9,  //
                                      1, 2, 9};
    CHECK(solve_assignment(wide, 2, 3) == std::vector<int>{1, 0});
    // 3 rows, 1 col: only the cheapest row is assigned.
    const std::vector<double> tall = {3, 0.5, 2};
    CHECK(solve_assignment(tall, 3, 1) == std::vector<int>{-1, 0, -1});
    CHECK(solve_assignment({}, 0, 4).empty());
    CHECK(solve_assignment({}, 2, 0) == std::vector<int>{-1, -1});
    CHECK_THROWS(solve_assignment({1, 2, 3}, 2, 2));
}

TEST_CASE("solve_assignment equals brute force on random matrices up to 6x6") {
    std::mt19937 rng(12345);  // fixed seed: deterministic, yet hundreds of different problems
    std::uniform_real_distribution<double> u(0.0, 10.0);
    for (int trial = 0; trial < 300; ++trial) {
        const int rows = 1 + trial % 6, cols = 1 + (trial / 6) % 6;
        std::vector<double> c(rows * cols);
        for (auto& v : c) v = (trial % 3 == 0) ? std::floor(u(rng)) : u(rng);  // ties too
        const auto a = solve_assignment(c, rows, cols);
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
        REQUIRE(total(c, cols, a) == Approx(brute_force(c, rows, cols)).margin(1e-9));
    }
}
