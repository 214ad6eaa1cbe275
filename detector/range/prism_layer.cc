#include "detector/range/prism_layer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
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

void ScorePoints(const core::ImageF& points_C, const core::ImageF& probabilities,
                 const core::Transform& X_RC, const core::Transform& X_VR, ScoredPoints* out) {
  const std::size_t pixels = static_cast<std::size_t>(points_C.width()) * points_C.height();
  out->points_R.clear();
  out->points_V.clear();
  out->probability.clear();
  out->points_R.reserve(pixels);
  out->points_V.reserve(pixels);
  out->probability.reserve(pixels);
  for (int y = 0; y < points_C.height(); ++y) {
    for (int x = 0; x < points_C.width(); ++x) {
      const float p = probabilities.at(x, y);
      const core::Vec3 p_C(points_C.at(x, y, 0), points_C.at(x, y, 1), points_C.at(x, y, 2));
      if (!std::isfinite(p) || !p_C.allFinite()) continue;
      out->points_R.push_back(X_RC * p_C);
      out->points_V.push_back(X_VR * out->points_R.back());
      out->probability.push_back(p);
    }
  }
}

namespace {

// The seed cells (floor cells holding a candidate point) in (x, y) order, the order of
// std::set<Cell>, and for each cell the seeds within `reach` cells of it: a dense grid over the
// seeds' bounding box widened by `reach` (a compressed list of neighbouring seeds per cell), or a
// sorted list where the seeds spread too far for one.
class SeedCells {
 public:
  SeedCells(const ScoredPoints& points, const PrismConfig& config, int reach) : reach_(reach) {
    const auto for_each_seed = [&](const auto& f) {
      for (std::size_t i = 0; i < points.points_V.size(); ++i) {
        if (points.probability[i] >= config.candidate_probability) {
          f(CellOf(points.points_V[i], config.prism_step_m));
        }
      }
    };
    bool any = false;
    for_each_seed([&](const Cell& c) {
      lo_ = any ? Cell{std::min(lo_.first, c.first), std::min(lo_.second, c.second)} : c;
      hi_ = any ? Cell{std::max(hi_.first, c.first), std::max(hi_.second, c.second)} : c;
      any = true;
    });
    if (!any) return;
    lo_ = {lo_.first - reach, lo_.second - reach};
    hi_ = {hi_.first + reach, hi_.second + reach};
    const double step = config.prism_step_m;
    metric_lo_ = {(lo_.first - 1.0) * step, (lo_.second - 1.0) * step};
    metric_hi_ = {(hi_.first + 2.0) * step, (hi_.second + 2.0) * step};
    const int64_t nx = int64_t{hi_.first} - lo_.first + 1,
                  ny = int64_t{hi_.second} - lo_.second + 1;
    if (nx * ny > kMaxGridCells) {
      for_each_seed([&](const Cell& c) { cells_.push_back(c); });
      std::sort(cells_.begin(), cells_.end());
      cells_.erase(std::unique(cells_.begin(), cells_.end()), cells_.end());
      return;
    }
    ny_ = static_cast<int>(ny);
    std::vector<uint8_t> is_seed(static_cast<std::size_t>(nx * ny), 0);
    for_each_seed([&](const Cell& c) { is_seed[GridIndex(c)] = 1; });
    for (std::size_t g = 0; g < is_seed.size(); ++g) {
      if (is_seed[g]) {
        cells_.push_back(
            {lo_.first + static_cast<int>(g / ny_), lo_.second + static_cast<int>(g % ny_)});
      }
    }
    // Each seed listed at every cell within reach: counts, offsets, then the lists.
    near_begin_.assign(is_seed.size() + 1, 0);
    const auto for_each_near_cell = [&](const auto& f) {
      for (std::size_t s = 0; s < cells_.size(); ++s) {
        for (int dx = -reach; dx <= reach; ++dx) {
          for (int dy = -reach; dy <= reach; ++dy) {
            f(GridIndex({cells_[s].first + dx, cells_[s].second + dy}), static_cast<int>(s));
          }
        }
      }
    };
    for_each_near_cell([&](std::size_t g, int) { ++near_begin_[g + 1]; });
    std::partial_sum(near_begin_.begin(), near_begin_.end(), near_begin_.begin());
    near_seeds_.resize(static_cast<std::size_t>(near_begin_.back()));
    std::vector<int> filled(near_begin_.begin(), near_begin_.end() - 1);
    for_each_near_cell([&](std::size_t g, int s) { near_seeds_[filled[g]++] = s; });
  }

  const std::vector<Cell>& cells() const { return cells_; }
  // Whether a point lies a cell or more outside the widened box: a test without CellOf's
  // divisions for the many points far from every seed.
  bool FarOutside(const core::Vec3& p_V) const {
    return !(p_V.x() >= metric_lo_.x() && p_V.x() <= metric_hi_.x() && p_V.y() >= metric_lo_.y() &&
             p_V.y() <= metric_hi_.y());
  }
  // f(seed index) for every seed within `reach` cells of c.
  template <class F>
  void ForEachNear(const Cell& c, const F& f) const {
    if (!Inside(c)) return;
    if (!near_begin_.empty()) {
      const std::size_t g = GridIndex(c);
      for (int k = near_begin_[g]; k < near_begin_[g + 1]; ++k) f(near_seeds_[k]);
      return;
    }
    for (int dx = -reach_; dx <= reach_; ++dx) {
      for (int dy = -reach_; dy <= reach_; ++dy) {
        const Cell n{c.first + dx, c.second + dy};
        const auto it = std::lower_bound(cells_.begin(), cells_.end(), n);
        if (it != cells_.end() && *it == n) f(static_cast<int>(it - cells_.begin()));
      }
    }
  }

 private:
  static constexpr int64_t kMaxGridCells = int64_t{1} << 18;  // 100 m x 100 m of 0.2 m cells
  bool Inside(const Cell& c) const {
    return c.first >= lo_.first && c.first <= hi_.first && c.second >= lo_.second &&
           c.second <= hi_.second;
  }
  std::size_t GridIndex(const Cell& c) const {
    return static_cast<std::size_t>(c.first - lo_.first) * ny_ + (c.second - lo_.second);
  }
  int reach_;
  Cell lo_{0, 0}, hi_{-1, -1};                           // the widened bounding box
  Eigen::Vector2d metric_lo_{0, 0}, metric_hi_{-1, -1};  // it with a cell more on each side, m
  int ny_ = 0;
  // Dense grid (x-major): the seeds near cell g are near_seeds_[near_begin_[g], near_begin_[g +
  // 1]).
  std::vector<int> near_begin_, near_seeds_;
  std::vector<Cell> cells_;
};

}  // namespace

std::vector<Prism> CandidatePrisms(const ScoredPoints& points, const PrismConfig& config,
                                   PrismFeatureSet set) {
  const double half = 0.5 * config.prism_width_m;
  const int reach = static_cast<int>(std::ceil(half / config.prism_step_m));
  const SeedCells seeds(points, config, reach);
  std::vector<Prism> prisms(seeds.cells().size());
  for (std::size_t s = 0; s < prisms.size(); ++s) {
    prisms[s].centre_V = {(seeds.cells()[s].first + 0.5) * config.prism_step_m,
                          (seeds.cells()[s].second + 0.5) * config.prism_step_m};
  }
  // Each point into every prism that holds it, in point order (so each prism's points ascend):
  // the prisms centred within `reach` cells of the point's cell.
  for (std::size_t i = 0; i < points.points_V.size(); ++i) {
    const core::Vec3& p = points.points_V[i];
    if (!(p.z() >= 0 && p.z() <= config.prism_height_m) || seeds.FarOutside(p)) continue;
    seeds.ForEachNear(CellOf(p, config.prism_step_m), [&](int s) {
      Prism& prism = prisms[s];
      if (std::abs(p.x() - prism.centre_V.x()) <= half &&
          std::abs(p.y() - prism.centre_V.y()) <= half) {
        prism.points.push_back(static_cast<int>(i));
      }
    });
  }
  // A seed above its prism's top holds none of its points: no prism.
  prisms.erase(
      std::remove_if(prisms.begin(), prisms.end(), [](const Prism& p) { return p.points.empty(); }),
      prisms.end());
  for (Prism& prism : prisms) prism.features = Features(prism.points, points, set);
  return prisms;
}

double MeanProbability(const Prism& prism, const ScoredPoints& points) {
  double sum = 0;
  for (int i : prism.points) sum += points.probability[i];
  return prism.points.empty() ? 0.0 : sum / prism.points.size();
}

std::vector<Prism> SuppressNonMaxima(const std::vector<Prism>& prisms, const PrismConfig& config) {
  std::vector<int> order(prisms.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return prisms[a].score > prisms[b].score; });
  std::vector<Prism> kept;
  for (int i : order) {
    const Prism& p = prisms[i];
    const bool near_kept = std::any_of(kept.begin(), kept.end(), [&](const Prism& k) {
      return (k.centre_V - p.centre_V).norm() < config.nms_radius_m;
    });
    if (!near_kept) kept.push_back(p);
  }
  return kept;
}

}  // namespace tofir::detector
