// Track-to-object assignment: greedy global nearest neighbour or optimal (Hungarian).
#pragma once

#include <vector>

namespace persontrack::perception {

// cost is rows x cols, row-major; entries above `gate` are forbidden. Returns, per row, the
// assigned column or -1.
// Greedy: repeatedly takes the cheapest remaining pair (the thesis's GNN).
std::vector<int> assign_greedy(const std::vector<float>& cost, int rows, int cols, float gate);
// Hungarian (Kuhn-Munkres, O(n^3)): minimises the summed cost of the gated pairs.
std::vector<int> assign_hungarian(const std::vector<float>& cost, int rows, int cols, float gate);

}  // namespace persontrack::perception
