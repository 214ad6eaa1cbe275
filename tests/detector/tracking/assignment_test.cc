#include "detector/tracking/assignment.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/rng.h"
#include "tests/test_util.h"

namespace tofir::detector {
namespace {

namespace fs = std::filesystem;

// A random n x m cost matrix: uniform in [0, 10) or, with integer_costs, integers 0..3 (many
// ties); each entry forbidden with probability forbidden_fraction.
Eigen::MatrixXd RandomCost(core::Rng* rng, int n, int m, double forbidden_fraction,
                           bool integer_costs) {
  Eigen::MatrixXd cost(n, m);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      const double c = integer_costs ? static_cast<double>(rng->Below(4)) : rng->Uniform(0, 10);
      cost(i, j) = rng->Uniform() < forbidden_fraction ? kForbidden : c;
    }
  }
  return cost;
}

// The best partial assignment by enumerating every one: most allowed pairs, then least cost.
struct Best {
  int pairs = -1;
  double cost = 0;
};
void Enumerate(const Eigen::MatrixXd& cost, int row, std::vector<char>* used, int pairs, double sum,
               Best* best) {
  if (row == cost.rows()) {
    if (pairs > best->pairs || (pairs == best->pairs && sum < best->cost)) *best = {pairs, sum};
    return;
  }
  Enumerate(cost, row + 1, used, pairs, sum, best);  // row unassigned
  for (int j = 0; j < cost.cols(); ++j) {
    if ((*used)[j] || cost(row, j) == kForbidden) continue;
    (*used)[j] = 1;
    Enumerate(cost, row + 1, used, pairs + 1, sum + cost(row, j), best);
    (*used)[j] = 0;
  }
}

// Each column at most once, no forbidden pair; returns the number of pairs.
int CheckValid(const Eigen::MatrixXd& cost, const std::vector<int>& columns) {
  EXPECT_EQ(columns.size(), static_cast<size_t>(cost.rows()));
  std::vector<int> count(cost.cols(), 0);
  int pairs = 0;
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] < 0) continue;
    EXPECT_LT(columns[i], cost.cols());
    EXPECT_NE(cost(static_cast<Eigen::Index>(i), columns[i]), kForbidden) << "row " << i;
    EXPECT_EQ(++count[columns[i]], 1) << "column " << columns[i];
    ++pairs;
  }
  return pairs;
}

TEST(Assignment, MatchesExhaustiveEnumerationOnSmallMatrices) {
  core::Rng rng(3, core::Stream::kDataset);
  for (int trial = 0; trial < 600; ++trial) {
    const int n = 1 + static_cast<int>(rng.Below(6)), m = 1 + static_cast<int>(rng.Below(6));
    const double forbidden = (trial % 3) * 0.25;  // 0, 0.25, 0.5
    const Eigen::MatrixXd cost = RandomCost(&rng, n, m, forbidden, trial % 2 == 1);
    const std::vector<int> columns = SolveAssignment(cost);
    std::vector<char> used(m, 0);
    Best best;
    Enumerate(cost, 0, &used, 0, 0, &best);
    // Sums of at most six costs below 10: rounding is ~1e-14, so 1e-9 separates real gaps.
    EXPECT_EQ(CheckValid(cost, columns), best.pairs) << "trial " << trial << "\n" << cost;
    EXPECT_NEAR(AssignmentCost(cost, columns), best.cost, 1e-9) << "trial " << trial;
  }
}

TEST(Assignment, PrefersMoreAllowedPairsOverLowerCost) {
  // Row 1 can only take column 0: {0 -> 1, 1 -> 0} (cost 101, two pairs) beats {0 -> 0}
  // (cost 1, one pair).
  Eigen::MatrixXd cost(2, 2);
  cost << 1, 100, 1, kForbidden;
  EXPECT_EQ(SolveAssignment(cost), (std::vector<int>{1, 0}));
  // A row with every pair forbidden stays unassigned; so does everything in an all-forbidden
  // matrix.
  Eigen::MatrixXd gated(2, 3);
  gated << kForbidden, kForbidden, kForbidden, 5, 2, 7;
  EXPECT_EQ(SolveAssignment(gated), (std::vector<int>{-1, 1}));
  EXPECT_EQ(SolveAssignment(Eigen::MatrixXd::Constant(2, 2, kForbidden)),
            (std::vector<int>{-1, -1}));
  EXPECT_EQ(SolveAssignment(Eigen::MatrixXd(3, 0)), (std::vector<int>{-1, -1, -1}));
}

TEST(Assignment, TiesBreakTowardsLowerIndices) {
  // All costs equal: each row takes the lowest free column, in row order; in a tall matrix
  // each column takes the lowest free row.
  EXPECT_EQ(SolveAssignment(Eigen::MatrixXd::Zero(3, 3)), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(SolveAssignment(Eigen::MatrixXd::Ones(2, 4)), (std::vector<int>{0, 1}));
  EXPECT_EQ(SolveAssignment(Eigen::MatrixXd::Ones(4, 2)), (std::vector<int>{0, 1, -1, -1}));
}

// scipy.optimize.linear_sum_assignment of each matrix file, as one line of columns per matrix
// (-1 for unassigned rows).
std::vector<std::vector<int>> ScipyAssignments(const std::vector<fs::path>& files) {
  std::string command = std::string(TOFIR_PYTHON) +
                        " -c \"import numpy as n,sys;from scipy.optimize import "
                        "linear_sum_assignment as l\n"
                        "for f in sys.argv[1:]:\n"
                        " c=n.loadtxt(f,ndmin=2);r,k=l(c);a=-n.ones(c.shape[0],int);a[r]=k;"
                        "print(' '.join(map(str,a)))\"";
  for (const fs::path& f : files) command += " '" + f.string() + "'";
  std::string output;
  EXPECT_EQ(testing::RunCommand(command, &output), 0) << output;
  std::vector<std::vector<int>> result;
  std::istringstream lines(output);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream values(line);
    result.emplace_back();
    for (int c; values >> c;) result.back().push_back(c);
  }
  return result;
}

void WriteMatrix(const Eigen::MatrixXd& cost, const fs::path& file) {
  std::ofstream out(file);
  char value[32];
  for (Eigen::Index i = 0; i < cost.rows(); ++i) {
    for (Eigen::Index j = 0; j < cost.cols(); ++j) {
      std::snprintf(value, sizeof(value), "%.17g ", cost(i, j));  // "inf" for kForbidden
      out << value;
    }
    out << "\n";
  }
}

TEST(Assignment, MatchesScipyOnLargerMatrices) {
  // Continuous random costs have a unique optimum (almost surely), so the assignments must be
  // equal, not only their costs. The sparse cases keep a full matching feasible (scipy rejects
  // infeasible ones), which 10 % forbidden entries in 40 x 50 leave with near certainty.
  struct Case {
    int n, m;
    double forbidden;
  };
  const std::vector<Case> cases = {{40, 40, 0},   {30, 55, 0},   {70, 25, 0},   {80, 80, 0},
                                   {40, 50, 0.1}, {50, 40, 0.1}, {60, 60, 0.05}};
  core::Rng rng(11, core::Stream::kDataset);
  const fs::path dir = testing::TempDir("assignment_scipy");
  std::vector<Eigen::MatrixXd> costs;
  std::vector<fs::path> files;
  for (size_t k = 0; k < cases.size(); ++k) {
    costs.push_back(RandomCost(&rng, cases[k].n, cases[k].m, cases[k].forbidden, false));
    files.push_back(dir / ("cost" + std::to_string(k) + ".txt"));
    WriteMatrix(costs.back(), files.back());
  }
  const std::vector<std::vector<int>> expected = ScipyAssignments(files);
  ASSERT_EQ(expected.size(), cases.size());
  for (size_t k = 0; k < cases.size(); ++k) {
    const std::vector<int> columns = SolveAssignment(costs[k]);
    EXPECT_EQ(CheckValid(costs[k], columns), std::min(cases[k].n, cases[k].m));
    EXPECT_EQ(columns, expected[k]) << "case " << k;
  }
}

}  // namespace
}  // namespace tofir::detector
