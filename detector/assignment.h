// Exact linear assignment (rectangular Hungarian / Jonker-Volgenant shortest augmenting paths).
#ifndef FFD_DETECTOR_ASSIGNMENT_H_
#define FFD_DETECTOR_ASSIGNMENT_H_

#include <vector>

namespace ffd::detector {

// Minimum-cost assignment for a `rows` x `cols` cost matrix stored row-major in `cost`.
// Returns, for each row, its column, or -1. Exactly min(rows, cols) rows are assigned, each column
// at most once, and the total cost is minimal among all such assignments. O(n^2 m), n = min side.
// Costs must be finite (throws std::invalid_argument otherwise).
std::vector<int> SolveAssignment(const std::vector<double>& cost, int rows, int cols);

// Sum of cost over the assigned rows.
double AssignmentCost(const std::vector<double>& cost, int cols,
                      const std::vector<int>& row_to_col);

}  // namespace ffd::detector

#endif  // FFD_DETECTOR_ASSIGNMENT_H_
