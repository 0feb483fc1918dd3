// Minimum-cost assignment (Hungarian / Kuhn-Munkres with potentials, O(n^2 m)).
#pragma once

#include <vector>

namespace persontrack::eval {

// cost is rows x cols, row-major. Returns, for each row, its assigned column, or -1 when
// rows > cols left it out. Every row (if rows <= cols) or every column (otherwise) is assigned
// and the sum of the chosen costs is minimal. Costs must be finite.
std::vector<int> solve_assignment(const std::vector<double>& cost, int rows, int cols);

}  // namespace persontrack::eval
