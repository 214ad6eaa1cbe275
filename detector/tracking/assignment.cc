#include "detector/tracking/assignment.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/error.h"

namespace tofir::detector {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The matching and the dual variables of the shortest augmenting path method (rows <= cols).
struct LsapState {
  std::vector<double> u, v;      // row and column duals
  std::vector<int> col_for_row;  // -1 where unmatched
  std::vector<int> row_for_col;  // -1 where unmatched
};

// One Dijkstra search from an unmatched row over reduced costs cost - u - v.
struct PathSearch {
  std::vector<double> shortest;  // per column: reduced distance from the start row
  std::vector<int> path;         // per column: the row it was reached from
  std::vector<char> row_seen, col_seen;
  double min_val = 0;  // distance of the sink
  int sink = -1;       // the unmatched column the path ends in
};

// The cost matrix with +infinity replaced by a finite penalty. With the finite entries shifted
// to [0, span], any full assignment of k = min(n, m) pairs has a finite part in [0, k span], so a
// penalty above k span makes one more forbidden pair cost more than any finite difference: the
// least-cost full assignment has the fewest forbidden pairs (the most allowed ones, since any
// matching extends to a full one), and among those the least finite cost.
Eigen::MatrixXd WithFinitePenalty(const Eigen::MatrixXd& cost) {
  double lo = kInf, hi = -kInf;
  for (Eigen::Index j = 0; j < cost.cols(); ++j) {
    for (Eigen::Index i = 0; i < cost.rows(); ++i) {
      const double c = cost(i, j);
      TOFIR_CHECK(!std::isnan(c) && c != -kInf);
      if (c == kForbidden) continue;
      lo = std::min(lo, c);
      hi = std::max(hi, c);
    }
  }
  if (lo == kInf) lo = hi = 0;  // every pair forbidden
  const double k = static_cast<double>(std::min(cost.rows(), cost.cols()));
  const double penalty = k * (hi - lo) + 1;
  return cost.unaryExpr([&](double c) { return c == kForbidden ? penalty : c - lo; });
}

// Crouse 2016, Algorithm 1, the search loop: grows the shortest path tree until it reaches an
// unmatched column. All costs are finite and rows <= cols, so an unseen column always remains.
PathSearch FindShortestPath(const Eigen::MatrixXd& cost, int start_row, const LsapState& s) {
  const int n = static_cast<int>(cost.rows()), m = static_cast<int>(cost.cols());
  PathSearch p;
  p.shortest.assign(m, kInf);
  p.path.assign(m, -1);
  p.row_seen.assign(n, 0);
  p.col_seen.assign(m, 0);
  int i = start_row;
  while (p.sink < 0) {
    p.row_seen[i] = 1;
    int best = -1;
    for (int j = 0; j < m; ++j) {
      if (p.col_seen[j]) continue;
      const double r = p.min_val + cost(i, j) - s.u[i] - s.v[j];
      if (r < p.shortest[j]) {
        p.path[j] = i;
        p.shortest[j] = r;
      }
      // Least distance; at a tie an unmatched column, then the lower index.
      if (best < 0 || p.shortest[j] < p.shortest[best] ||
          (p.shortest[j] == p.shortest[best] && s.row_for_col[j] < 0 && s.row_for_col[best] >= 0)) {
        best = j;
      }
    }
    p.min_val = p.shortest[best];
    p.col_seen[best] = 1;
    if (s.row_for_col[best] < 0) {
      p.sink = best;
    } else {
      i = s.row_for_col[best];
    }
  }
  return p;
}

// Dual update that keeps the reduced costs non-negative and zero on the matching.
void UpdateDuals(int start_row, const PathSearch& p, LsapState* s) {
  s->u[start_row] += p.min_val;
  for (size_t i = 0; i < s->u.size(); ++i) {
    if (p.row_seen[i] && static_cast<int>(i) != start_row) {
      s->u[i] += p.min_val - p.shortest[s->col_for_row[i]];
    }
  }
  for (size_t j = 0; j < s->v.size(); ++j) {
    if (p.col_seen[j]) s->v[j] -= p.min_val - p.shortest[j];
  }
}

// Flips the matching along the path from the sink back to the start row.
void Augment(int start_row, const PathSearch& p, LsapState* s) {
  int j = p.sink;
  while (true) {
    const int i = p.path[j];
    s->row_for_col[j] = i;
    std::swap(s->col_for_row[i], j);
    if (i == start_row) break;
  }
}

// Rows <= cols, finite costs: every row is matched.
std::vector<int> SolveWide(const Eigen::MatrixXd& cost) {
  LsapState s;
  s.u.assign(cost.rows(), 0);
  s.v.assign(cost.cols(), 0);
  s.col_for_row.assign(cost.rows(), -1);
  s.row_for_col.assign(cost.cols(), -1);
  for (int row = 0; row < cost.rows(); ++row) {
    const PathSearch p = FindShortestPath(cost, row, s);
    UpdateDuals(row, p, &s);
    Augment(row, p, &s);
  }
  return s.col_for_row;
}

}  // namespace

std::vector<int> SolveAssignment(const Eigen::MatrixXd& cost) {
  std::vector<int> columns(cost.rows(), -1);
  if (cost.rows() == 0 || cost.cols() == 0) return columns;
  const Eigen::MatrixXd finite = WithFinitePenalty(cost);

  // A tall matrix is solved on its transpose: each column gets a row.
  if (cost.rows() <= cost.cols()) {
    columns = SolveWide(finite);
  } else {
    const std::vector<int> rows = SolveWide(finite.transpose());
    for (size_t j = 0; j < rows.size(); ++j) columns[rows[j]] = static_cast<int>(j);
  }

  // Pairs that only the penalty made possible are no assignment.
  for (Eigen::Index i = 0; i < cost.rows(); ++i) {
    if (columns[i] >= 0 && cost(i, columns[i]) == kForbidden) columns[i] = -1;
  }
  return columns;
}

double AssignmentCost(const Eigen::MatrixXd& cost, const std::vector<int>& columns) {
  double total = 0;
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] >= 0) total += cost(static_cast<Eigen::Index>(i), columns[i]);
  }
  return total;
}

}  // namespace tofir::detector
