#include "eval/metrics/detection_pr.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/error.h"

namespace tofir::eval {

namespace {

// Indices of `d` by descending score, ties in input order.
std::vector<std::size_t> ByScore(const std::vector<ScoredDetection>& d) {
  std::vector<std::size_t> order(d.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&d](std::size_t a, std::size_t b) { return d[a].score > d[b].score; });
  return order;
}

bool Ignored(const FrameDetections& f, std::size_t person) {
  return !f.people_ignored.empty() && f.people_ignored[person];
}

// The nearest person within radius_m of `at` that `eligible` accepts (-1 when none), and its
// distance in *distance_m.
template <class Eligible>
int NearestPerson(const FrameDetections& f, const Eigen::Vector2d& at, double radius_m,
                  const Eligible& eligible, double* distance_m) {
  int best = -1;
  *distance_m = radius_m;
  for (std::size_t p = 0; p < f.people_m.size(); ++p) {
    const double e = (f.people_m[p] - at).norm();
    if (eligible(p) && e <= *distance_m) {
      best = static_cast<int>(p);
      *distance_m = e;
    }
  }
  return best;
}

void MatchFrame(const FrameDetections& f, double radius_m, std::vector<DetectionMatch>* out) {
  std::vector<bool> taken(f.people_m.size(), false);
  for (std::size_t i : ByScore(f.detections)) {
    const ScoredDetection& d = f.detections[i];
    if (!std::isfinite(d.score)) throw core::Error("detection matching: a score is not finite");
    double error_m = 0;
    const int best = NearestPerson(
        f, d.position_m, radius_m, [&](std::size_t p) { return !taken[p] && !Ignored(f, p); },
        &error_m);
    if (best < 0 && NearestPerson(
                        f, d.position_m, radius_m, [&](std::size_t p) { return Ignored(f, p); },
                        &error_m) >= 0) {
      continue;  // on an ignored person: neither a find nor a false positive
    }
    DetectionMatch m;
    m.score = d.score;
    if (best >= 0) {
      taken[best] = true;
      m.true_positive = true;
      m.error_m = error_m;
      m.range_m = f.people_range_m[best];
    }
    out->push_back(m);
  }
}

}  // namespace

DetectionCurve MatchDetections(const std::vector<FrameDetections>& frames, double match_radius_m) {
  if (!(match_radius_m > 0)) throw core::Error("detection matching: the radius must be > 0");
  DetectionCurve c;
  c.frames = static_cast<int>(frames.size());
  for (const FrameDetections& f : frames) {
    if (f.people_m.size() != f.people_range_m.size() ||
        (!f.people_ignored.empty() && f.people_ignored.size() != f.people_m.size())) {
      throw core::Error(
          "detection matching: a frame's people, ranges and ignore flags differ in number");
    }
    for (std::size_t p = 0; p < f.people_m.size(); ++p) c.people += Ignored(f, p) ? 0 : 1;
    MatchFrame(f, match_radius_m, &c.matches);
  }
  std::stable_sort(
      c.matches.begin(), c.matches.end(),
      [](const DetectionMatch& a, const DetectionMatch& b) { return a.score > b.score; });
  int tp = 0, fp = 0;
  for (const DetectionMatch& m : c.matches) {
    (m.true_positive ? tp : fp) += 1;
    c.recall.push_back(c.people > 0 ? static_cast<double>(tp) / c.people : 0.0);
    c.precision.push_back(static_cast<double>(tp) / (tp + fp));
    c.fppf.push_back(c.frames > 0 ? static_cast<double>(fp) / c.frames : 0.0);
    c.threshold.push_back(m.score);
  }
  return c;
}

double AveragePrecision(const DetectionCurve& c) {
  if (c.people == 0) return std::numeric_limits<double>::quiet_NaN();
  double ap = 0, envelope = 0, previous_recall = 0;
  // The envelope from the right, then the area over the recall steps.
  std::vector<double> interpolated(c.precision.size());
  for (std::size_t i = c.precision.size(); i-- > 0;) {
    envelope = std::max(envelope, c.precision[i]);
    interpolated[i] = envelope;
  }
  for (std::size_t i = 0; i < c.recall.size(); ++i) {
    ap += (c.recall[i] - previous_recall) * interpolated[i];
    previous_recall = c.recall[i];
  }
  return ap;
}

double LogAverageMissRate(const DetectionCurve& c) {
  if (c.people == 0) return std::numeric_limits<double>::quiet_NaN();
  constexpr int kPoints = 9;
  constexpr double kFloor = 1e-10;  // a miss rate of 0 counts as this (its log is finite)
  double log_sum = 0;
  for (int k = 0; k < kPoints; ++k) {
    const double ref = std::pow(10.0, -2.0 + 2.0 * k / (kPoints - 1));
    // Before the first detection: recall 0 at 0 false positives.
    double recall = 0;
    for (std::size_t i = 0; i < c.fppf.size() && c.fppf[i] <= ref; ++i) recall = c.recall[i];
    log_sum += std::log(std::max(1.0 - recall, kFloor));
  }
  return std::exp(log_sum / kPoints);
}

double PrecisionAtRecall(const DetectionCurve& c, double recall) {
  for (std::size_t i = 0; i < c.recall.size(); ++i) {
    if (c.recall[i] >= recall) return c.precision[i];
  }
  return 0.0;
}

}  // namespace tofir::eval
