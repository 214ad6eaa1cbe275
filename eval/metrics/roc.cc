#include "eval/metrics/roc.h"

#include <algorithm>
#include <cstdio>
#include <numeric>

#include "core/error.h"

namespace tofir::eval {

RocCurve ComputeRoc(const std::vector<double>& scores, const std::vector<int>& labels) {
  if (scores.size() != labels.size()) throw core::Error("ROC: scores and labels differ in size");
  RocCurve curve;
  for (int label : labels) (label != 0 ? curve.positives : curve.negatives) += 1;
  if (curve.positives == 0 || curve.negatives == 0) {
    throw core::Error("ROC: need both positive and negative ROIs (got " +
                      std::to_string(curve.positives) + " and " + std::to_string(curve.negatives) +
                      ")");
  }
  std::vector<std::size_t> order(scores.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return scores[a] > scores[b]; });
  // Lower the threshold one distinct score at a time (ties enter together).
  curve.points.push_back({0.0, 0.0, std::numeric_limits<double>::infinity()});
  double tp = 0, fp = 0;
  for (std::size_t i = 0; i < order.size();) {
    const double s = scores[order[i]];
    while (i < order.size() && scores[order[i]] == s) {
      (labels[order[i]] != 0 ? tp : fp) += 1;
      ++i;
    }
    curve.points.push_back({fp / curve.negatives, tp / curve.positives, s});
  }
  return curve;
}

double Auc(const RocCurve& curve) {
  double area = 0;
  for (std::size_t i = 1; i < curve.points.size(); ++i) {
    const RocPoint& a = curve.points[i - 1];
    const RocPoint& b = curve.points[i];
    area += (b.fpr - a.fpr) * 0.5 * (a.tpr + b.tpr);
  }
  return area;
}

double AveragePrecision(const RocCurve& curve) {
  double ap = 0;
  for (std::size_t i = 1; i < curve.points.size(); ++i) {
    const RocPoint& a = curve.points[i - 1];
    const RocPoint& b = curve.points[i];
    const double tp = b.tpr * curve.positives, fp = b.fpr * curve.negatives;
    if (tp + fp > 0) ap += (b.tpr - a.tpr) * tp / (tp + fp);
  }
  return ap;
}

double TprAtFpr(const RocCurve& curve, double max_fpr) {
  double best = 0;
  for (const RocPoint& p : curve.points) {
    if (p.fpr <= max_fpr) best = std::max(best, p.tpr);
  }
  return best;
}

double MaxTpr(const std::vector<double>& scores, const std::vector<int>& labels, double floor) {
  int positives = 0, reached = 0;
  for (std::size_t i = 0; i < scores.size(); ++i) {
    if (labels[i] == 0) continue;
    ++positives;
    reached += scores[i] > floor;
  }
  return positives == 0 ? 0.0 : static_cast<double>(reached) / positives;
}

std::string RocCsv(const RocCurve& curve) {
  std::string out = "fpr,tpr,threshold\n";
  char line[128];
  for (const RocPoint& p : curve.points) {
    std::snprintf(line, sizeof(line), "%.12g,%.12g,%.17g\n", p.fpr, p.tpr, p.threshold);
    out += line;
  }
  return out;
}

}  // namespace tofir::eval
