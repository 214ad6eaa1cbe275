#include "detector/thermal/validation.h"

#include <algorithm>
#include <numeric>

#include "core/error.h"

namespace tofir::detector {
namespace {

std::vector<std::size_t> Order(const std::vector<double>& scores) {
  std::vector<std::size_t> order(scores.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return scores[a] < scores[b]; });
  return order;
}

}  // namespace

double RankAuc(const std::vector<double>& scores, const std::vector<int>& labels) {
  TOFIR_CHECK(scores.size() == labels.size());
  const std::vector<std::size_t> order = Order(scores);
  double rank_sum = 0;  // sum of the positives' mid-ranks (1-based)
  double positives = 0;
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j < order.size() && scores[order[j]] == scores[order[i]]) ++j;
    const double mid_rank = 0.5 * (static_cast<double>(i + 1) + static_cast<double>(j));
    for (std::size_t k = i; k < j; ++k) {
      if (labels[order[k]] != 0) {
        rank_sum += mid_rank;
        positives += 1;
      }
    }
    i = j;
  }
  const double negatives = static_cast<double>(scores.size()) - positives;
  if (positives == 0 || negatives == 0) return 0.5;
  return (rank_sum - positives * (positives + 1) / 2) / (positives * negatives);
}

double YoudenThreshold(const std::vector<double>& scores, const std::vector<int>& labels) {
  TOFIR_CHECK(scores.size() == labels.size() && !scores.empty());
  const std::vector<std::size_t> order = Order(scores);
  double positives = 0;
  for (int label : labels) positives += label != 0;
  const double negatives = static_cast<double>(scores.size()) - positives;
  if (positives == 0 || negatives == 0) return scores[order.front()];
  // Walk the threshold up from below the lowest score; everything above it is accepted.
  double tp = positives, fp = negatives;
  double best_j = 1.0 - 1.0, best = scores[order.front()] - 1.0;
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j < order.size() && scores[order[j]] == scores[order[i]]) {
      (labels[order[j]] != 0 ? tp : fp) -= 1;
      ++j;
    }
    const double youden = tp / positives - fp / negatives;
    if (youden > best_j) {
      best_j = youden;
      best = j < order.size() ? 0.5 * (scores[order[i]] + scores[order[j]]) : scores[order[i]];
    }
    i = j;
  }
  return best;
}

}  // namespace tofir::detector
