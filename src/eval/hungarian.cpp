// Hungarian algorithm with row/column potentials and augmenting shortest paths.
#include "persontrack/eval/hungarian.h"

#include <limits>
#include <stdexcept>

namespace persontrack::eval {
namespace {

// Requires n <= m. a is n x m row-major. Returns column per row.
std::vector<int> solve_wide(const std::vector<double>& a, int n, int m) {
    const double inf = std::numeric_limits<double>::infinity();
    // 1-based potentials; p[j] = row matched to column j (0 = none), column 0 is the virtual root.
    std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0);
    std::vector<int> p(m + 1, 0), way(m + 1, 0);
    for (int i = 1; i <= n; ++i) {
        p[0] = i;
        int j0 = 0;
        std::vector<double> minv(m + 1, inf);
        std::vector<char> used(m + 1, 0);
        do {  // grow the alternating tree until it reaches a free column
            used[j0] = 1;
            const int i0 = p[j0];
            double delta = inf;
            int j1 = 0;
            for (int j = 1; j <= m; ++j) {
                if (used[j]) continue;
                const double cur = a[(i0 - 1) * m + (j - 1)] - u[i0] - v[j];
                if (cur < minv[j]) {
                    minv[j] = cur;
                    way[j] = j0;
                }
                if (minv[j] < delta) {
                    delta = minv[j];
                    j1 = j;
                }
            }
            for (int j = 0; j <= m; ++j) {
                if (used[j]) {
                    u[p[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
        } while (p[j0] != 0);
        do {  // flip the augmenting path
            const int j1 = way[j0];
            p[j0] = p[j1];
            j0 = j1;
        } while (j0 != 0);
    }
    std::vector<int> col_of_row(n, -1);
    for (int j = 1; j <= m; ++j)
        if (p[j] != 0) col_of_row[p[j] - 1] = j - 1;
    return col_of_row;
}

}  // namespace

std::vector<int> solve_assignment(const std::vector<double>& cost, int rows, int cols) {
    if (rows < 0 || cols < 0 || cost.size() != static_cast<size_t>(rows) * cols)
        throw std::invalid_argument("solve_assignment: cost size does not match rows x cols");
    if (rows == 0) return {};
    if (cols == 0) return std::vector<int>(rows, -1);
    if (rows <= cols) return solve_wide(cost, rows, cols);
    // Tall: solve the transpose, then invert the mapping.
    std::vector<double> t(cost.size());
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) t[c * rows + r] = cost[r * cols + c];
    const std::vector<int> row_of_col = solve_wide(t, cols, rows);
    std::vector<int> col_of_row(rows, -1);
    for (int c = 0; c < cols; ++c) col_of_row[row_of_col[c]] = c;
    return col_of_row;
}

}  // namespace persontrack::eval
