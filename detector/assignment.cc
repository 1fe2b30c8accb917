#include "detector/assignment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace ffd::detector {
namespace {

// Shortest augmenting path with potentials (Jonker-Volgenant style, e-maxx formulation), n <= m.
// a(i, j) is the cost of row i (1-based internally) and column j. Returns column per row.
template <typename CostFn>
std::vector<int> SolveTall(int n, int m, CostFn a) {
  const double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0), minv(m + 1);
  std::vector<int> p(m + 1, 0), way(m + 1, 0);  // p[j]: row matched to column j (0 = none)
  std::vector<char> used(m + 1);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::fill(minv.begin(), minv.end(), kInf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[j0] = 1;
      const int i0 = p[j0];
      double delta = kInf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double cur = a(i0 - 1, j - 1) - u[i0] - v[j];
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
    do {
      const int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> row_to_col(n, -1);
  for (int j = 1; j <= m; ++j) {
    if (p[j] != 0) row_to_col[p[j] - 1] = j - 1;
  }
  return row_to_col;
}

}  // namespace

std::vector<int> SolveAssignment(const std::vector<double>& cost, int rows, int cols) {
  if (rows < 0 || cols < 0 || cost.size() != static_cast<size_t>(rows) * cols) {
    throw std::invalid_argument("SolveAssignment: cost has " + std::to_string(cost.size()) +
                                " entries, expected rows * cols = " + std::to_string(rows) + " * " +
                                std::to_string(cols));
  }
  for (double c : cost) {
    if (!std::isfinite(c)) throw std::invalid_argument("SolveAssignment: non-finite cost");
  }
  if (rows == 0 || cols == 0) return std::vector<int>(rows, -1);
  if (rows <= cols) {
    return SolveTall(rows, cols,
                     [&](int i, int j) { return cost[static_cast<size_t>(i) * cols + j]; });
  }
  // More rows than columns: solve the transpose, then invert the mapping.
  const std::vector<int> col_to_row =
      SolveTall(cols, rows, [&](int i, int j) { return cost[static_cast<size_t>(j) * cols + i]; });
  std::vector<int> row_to_col(rows, -1);
  for (int c = 0; c < cols; ++c) row_to_col[col_to_row[c]] = c;
  return row_to_col;
}

double AssignmentCost(const std::vector<double>& cost, int cols,
                      const std::vector<int>& row_to_col) {
  double total = 0.0;
  for (size_t r = 0; r < row_to_col.size(); ++r) {
    if (row_to_col[r] >= 0) total += cost[r * cols + row_to_col[r]];
  }
  return total;
}

}  // namespace ffd::detector
