// Optimal assignment of tracks to detections (the rectangular linear assignment problem), in
// O(n^2 m) for n <= m (O(n^3) square), by the shortest augmenting path form of the Jonker-Volgenant
// algorithm (Jonker & Volgenant 1987; rectangular form as in Crouse, "On implementing 2D
// rectangular assignment algorithms", IEEE TAES 52(4), 2016, which scipy's linear_sum_assignment
// follows).
//
// cost(i, j) is the cost of giving detection j (column) to track i (row). Entries equal to
// kForbidden (+infinity, e.g. outside a gate) are never assigned. The solution is, among the
// assignments with the most allowed pairs, one of least total cost. When no pair is forbidden
// that is scipy's answer: min(n, m) pairs of least total cost.
//
// Deterministic tie-breaking: the smaller side (rows, or columns of a tall matrix) is augmented
// in index order; each shortest-path step takes the element of the other side at least reduced
// distance, at equal distance an unmatched one before a matched one, then the lower index.
#pragma once

#include <limits>
#include <vector>

#include <Eigen/Core>

namespace tofir::detector {

inline constexpr double kForbidden = std::numeric_limits<double>::infinity();

// For each row the column assigned to it, or -1. cost holds finite values or kForbidden (no
// NaN, no -infinity: TOFIR_CHECK); an empty matrix gives one -1 per row.
std::vector<int> SolveAssignment(const Eigen::MatrixXd& cost);

// The total cost of an assignment (the sum of cost(i, columns[i]) over assigned rows).
double AssignmentCost(const Eigen::MatrixXd& cost, const std::vector<int>& columns);

}  // namespace tofir::detector
