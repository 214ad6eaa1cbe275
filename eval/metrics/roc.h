// ROI-level ROC analysis (docs/detector.md): the curve as scikit-learn's roc_curve draws
// it (one point per distinct score, highest first, from (0, 0)), its area by the trapezoid
// rule (equal to roc_auc_score), TPR at a fixed FPR, and the highest TPR a classifier can reach
// when scores at its floor are never accepted (the Parzen window's ceiling).
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace tofir::eval {

struct RocPoint {
  double fpr = 0, tpr = 0;
  double threshold = 0;  // accept scores >= threshold
};

struct RocCurve {
  std::vector<RocPoint> points;  // fpr and tpr non-decreasing; first (0, 0), last (1, 1)
  int positives = 0, negatives = 0;
};

// core::Error when a class is missing or the sizes differ.
RocCurve ComputeRoc(const std::vector<double>& scores, const std::vector<int>& labels);
double Auc(const RocCurve& curve);
// The largest TPR among the curve's points with FPR <= max_fpr.
double TprAtFpr(const RocCurve& curve, double max_fpr);
// The average precision of the ranking (scikit-learn's average_precision_score): the sum over
// the curve's points of (recall step) x precision, precision = TP / (TP + FP) at the point.
double AveragePrecision(const RocCurve& curve);
// Fraction of positives with a score above `floor`.
double MaxTpr(const std::vector<double>& scores, const std::vector<int>& labels,
              double floor = -std::numeric_limits<double>::infinity());

// "fpr,tpr,threshold" rows.
std::string RocCsv(const RocCurve& curve);

}  // namespace tofir::eval
