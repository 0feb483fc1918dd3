// Greedy and Hungarian assignment on a gated cost matrix.
#include "persontrack/perception/assignment.h"

#include <algorithm>
#include <limits>
#include <tuple>

namespace persontrack::perception {

std::vector<int> assign_greedy(const std::vector<float>& cost, int rows, int cols, float gate) {
    std::vector<std::tuple<float, int, int>> pairs;
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c)
            if (cost[size_t(r) * cols + c] <= gate)
                pairs.emplace_back(cost[size_t(r) * cols + c], r, c);
    std::sort(pairs.begin(), pairs.end());
    std::vector<int> row_to(size_t(rows), -1);
    std::vector<char> col_used(size_t(cols), 0);
    for (const auto& [d, r, c] : pairs) {
        (void)d;
        if (row_to[size_t(r)] >= 0 || col_used[size_t(c)]) continue;
        row_to[size_t(r)] = c;
        col_used[size_t(c)] = 1;
    }
    return row_to;
}

std::vector<int> assign_hungarian(const std::vector<float>& cost, int rows, int cols, float gate) {
    std::vector<int> row_to(size_t(rows), -1);
    if (rows == 0 || cols == 0) return row_to;
    // Square matrix; a forbidden pair costs more than any set of allowed ones, so it is only
    // taken when nothing else fits and is then dropped.
    const int n = std::max(rows, cols);
    const double big = (double(gate) + 1.0) * (n + 1);
    std::vector<double> a(size_t(n + 1) * (n + 1), big);
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) {
            const float v = cost[size_t(r) * cols + c];
            a[size_t(r + 1) * (n + 1) + c + 1] = v <= gate ? v : big;
        }
    // Shortest augmenting path with potentials (e-maxx formulation), 1-based.
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> u(size_t(n + 1), 0), v(size_t(n + 1), 0);
    std::vector<int> p(size_t(n + 1), 0), way(size_t(n + 1), 0);
    for (int i = 1; i <= n; ++i) {
        p[0] = i;
        int j0 = 0;
        std::vector<double> minv(size_t(n + 1), inf);
        std::vector<char> used(size_t(n + 1), 0);
        do {
            used[size_t(j0)] = 1;
            const int i0 = p[size_t(j0)];
            double delta = inf;
            int j1 = 0;
            for (int j = 1; j <= n; ++j) {
                if (used[size_t(j)]) continue;
                const double cur = a[size_t(i0) * (n + 1) + j] - u[size_t(i0)] - v[size_t(j)];
                if (cur < minv[size_t(j)]) {
                    minv[size_t(j)] = cur;
                    way[size_t(j)] = j0;
                }
                if (minv[size_t(j)] < delta) {
                    delta = minv[size_t(j)];
                    j1 = j;
                }
            }
            for (int j = 0; j <= n; ++j) {
                if (used[size_t(j)]) {
                    u[size_t(p[size_t(j)])] += delta;
                    v[size_t(j)] -= delta;
                } else {
                    minv[size_t(j)] -= delta;
                }
            }
            j0 = j1;
        } while (p[size_t(j0)] != 0);
        do {
            const int j1 = way[size_t(j0)];
            p[size_t(j0)] = p[size_t(j1)];
            j0 = j1;
        } while (j0);
    }
    for (int j = 1; j <= n; ++j) {
        const int r = p[size_t(j)] - 1, c = j - 1;
        if (r < rows && c < cols && cost[size_t(r) * cols + c] <= gate) row_to[size_t(r)] = c;
    }
    return row_to;
}

}  // namespace persontrack::perception
