#include "detector/range/prism_layer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <utility>

#include "core/error.h"

namespace tofir::detector {

namespace {

constexpr std::array<double, 3> kLayerTops_m = {0.5, 1.0, 1.5};  // the fourth reaches the top

using Cell = std::pair<int, int>;

Cell CellOf(const core::Vec3& p_V, double step_m) {
  return {static_cast<int>(std::floor(p_V.x() / step_m)),
          static_cast<int>(std::floor(p_V.y() / step_m))};
}

int LayerOf(double z_m) {
  return static_cast<int>(std::upper_bound(kLayerTops_m.begin(), kLayerTops_m.end(), z_m) -
                          kLayerTops_m.begin());
}

Eigen::VectorXd Features(const std::vector<int>& members, const ScoredPoints& points,
                         PrismFeatureSet set) {
  std::vector<double> f;
  const double n = static_cast<double>(members.size());
  double sum = 0, max = 0, confident = 0;
  std::array<double, 5> histogram{};
  std::array<double, 4> layer_sum{}, layer_count{};
  for (int i : members) {
    const double p = points.probability[i];
    sum += p;
    max = std::max(max, p);
    confident += p >= 0.5;
    histogram[std::min(4, static_cast<int>(p * 5))] += 1;
    const int layer = LayerOf(points.points_V[i].z());
    layer_sum[layer] += p;
    layer_count[layer] += 1;
  }
  const double mean = sum / n;
  double squares = 0;
  for (int i : members) squares += std::pow(points.probability[i] - mean, 2);
  f = {std::log1p(n), mean, max, std::sqrt(squares / n), confident / n};
  for (double h : histogram) f.push_back(h / n);
  if (set == PrismFeatureSet::kLayered) {
    for (int l = 0; l < 4; ++l) {
      f.push_back(layer_count[l] > 0 ? layer_sum[l] / layer_count[l] : 0.0);
      f.push_back(layer_count[l] / n);
    }
  }
  return Eigen::Map<const Eigen::VectorXd>(f.data(), static_cast<Eigen::Index>(f.size()));
}

}  // namespace

std::vector<std::string> PrismFeatureNames(PrismFeatureSet set) {
  std::vector<std::string> names = {"log_points", "mean",   "max",    "stddev", "confident",
                                    "hist_0",     "hist_1", "hist_2", "hist_3", "hist_4"};
  if (set == PrismFeatureSet::kLayered) {
    for (int l = 0; l < 4; ++l) {
      names.push_back("layer" + std::to_string(l) + "_mean");
      names.push_back("layer" + std::to_string(l) + "_share");
    }
  }
  return names;
}

core::ImageF PointProbabilities(int width, int height, const std::vector<ScanSegment>& segments,
                                const std::vector<double>& probabilities) {
  TOFIR_CHECK(segments.size() == probabilities.size());
  core::ImageF sum(width, height, 1, 0.f), count(width, height, 1, 0.f);
  for (std::size_t s = 0; s < segments.size(); ++s) {
    for (int k = 0; k < segments[s].size(); ++k) {
      sum.at(segments[s].X(k), segments[s].Y(k)) += static_cast<float>(probabilities[s]);
      count.at(segments[s].X(k), segments[s].Y(k)) += 1.f;
    }
  }
  core::ImageF mean(width, height, 1, std::numeric_limits<float>::quiet_NaN());
  for (std::size_t i = 0; i < mean.size(); ++i) {
    if (count.values()[i] > 0) mean.values()[i] = sum.values()[i] / count.values()[i];
  }
  return mean;
}

ScoredPoints ScorePoints(const core::ImageF& points_C, const core::ImageF& probabilities,
                         const core::Transform& X_RC, const core::Transform& X_VR) {
  ScoredPoints out;
  const std::size_t pixels = static_cast<std::size_t>(points_C.width()) * points_C.height();
  out.points_R.reserve(pixels);
  out.points_V.reserve(pixels);
  out.probability.reserve(pixels);
  for (int y = 0; y < points_C.height(); ++y) {
    for (int x = 0; x < points_C.width(); ++x) {
      const float p = probabilities.at(x, y);
      const core::Vec3 p_C(points_C.at(x, y, 0), points_C.at(x, y, 1), points_C.at(x, y, 2));
      if (!std::isfinite(p) || !p_C.allFinite()) continue;
      out.points_R.push_back(X_RC * p_C);
      out.points_V.push_back(X_VR * out.points_R.back());
      out.probability.push_back(p);
    }
  }
  return out;
}

std::vector<Prism> CandidatePrisms(const ScoredPoints& points, const PrismConfig& config,
                                   PrismFeatureSet set) {
  // Every point by floor cell; the cells of candidate points seed the prisms (ordered
  // containers: a deterministic order).
  std::map<Cell, std::vector<int>> by_cell;
  std::set<Cell> seeds;
  for (std::size_t i = 0; i < points.points_V.size(); ++i) {
    const Cell c = CellOf(points.points_V[i], config.prism_step_m);
    by_cell[c].push_back(static_cast<int>(i));
    if (points.probability[i] >= config.candidate_probability) seeds.insert(c);
  }
  const double half = 0.5 * config.prism_width_m;
  const int reach = static_cast<int>(std::ceil(half / config.prism_step_m));
  std::vector<Prism> prisms;
  for (const Cell& seed : seeds) {
    Prism prism;
    prism.centre_V = {(seed.first + 0.5) * config.prism_step_m,
                      (seed.second + 0.5) * config.prism_step_m};
    for (int dx = -reach; dx <= reach; ++dx) {
      for (int dy = -reach; dy <= reach; ++dy) {
        const auto it = by_cell.find({seed.first + dx, seed.second + dy});
        if (it == by_cell.end()) continue;
        for (int i : it->second) {
          const core::Vec3& p = points.points_V[i];
          if (std::abs(p.x() - prism.centre_V.x()) <= half &&
              std::abs(p.y() - prism.centre_V.y()) <= half && p.z() >= 0 &&
              p.z() <= config.prism_height_m) {
            prism.points.push_back(i);
          }
        }
      }
    }
    if (prism.points.empty()) continue;  // the seed lies above the prism's top
    std::sort(prism.points.begin(), prism.points.end());
    prism.features = Features(prism.points, points, set);
    prisms.push_back(std::move(prism));
  }
  return prisms;
}

double MeanProbability(const Prism& prism, const ScoredPoints& points) {
  double sum = 0;
  for (int i : prism.points) sum += points.probability[i];
  return prism.points.empty() ? 0.0 : sum / prism.points.size();
}

std::vector<Prism> SuppressNonMaxima(std::vector<Prism> prisms, const PrismConfig& config) {
  std::stable_sort(prisms.begin(), prisms.end(),
                   [](const Prism& a, const Prism& b) { return a.score > b.score; });
  std::vector<Prism> kept;
  for (Prism& p : prisms) {
    const bool near_kept = std::any_of(kept.begin(), kept.end(), [&](const Prism& k) {
      return (k.centre_V - p.centre_V).norm() < config.nms_radius_m;
    });
    if (!near_kept) kept.push_back(std::move(p));
  }
  return kept;
}

}  // namespace tofir::detector
