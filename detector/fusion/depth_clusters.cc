#include "detector/fusion/depth_clusters.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "detector/fusion/thermal_depth_fusion.h"

namespace tofir::detector {

std::optional<core::ConfigProblem> DepthClusterConfig::CrossKeyProblem() const {
  if (floor_clearance_m >= ceiling_cut_m) {
    return core::ConfigProblem{"floor_clearance_m", "must be below ceiling_cut_m"};
  }
  if (min_extent_m > max_extent_m) {
    return core::ConfigProblem{"min_extent_m", "must be at most max_extent_m"};
  }
  if (max_bottom_m > max_height_m || min_height_m > max_height_m) {
    return core::ConfigProblem{"max_height_m", "must be at least min_height_m and max_bottom_m"};
  }
  if (max_height_m > ceiling_cut_m) {
    return core::ConfigProblem{"max_height_m", "must be at most ceiling_cut_m"};
  }
  return std::nullopt;
}

void DepthClusterConfig::Validate() const {
  core::ValidateConfigOrThrow(*this, "detector.depth_clusters");
}

namespace {

// The occupancy grid of step 2: x ahead in [0, max_range_m), y across in ±max_range_m.
struct FloorGrid {
  int cols = 0, rows = 0;
  double cell_m = 0, y0_m = 0;
  cv::Mat count;  // CV_32S points per cell
  std::vector<float> low_m, high_m;
  std::vector<std::vector<int>> points;  // point indices per cell
  int Cell(const core::Vec3& p_V) const {
    const int c = static_cast<int>(p_V.x() / cell_m);
    const int r = static_cast<int>((p_V.y() - y0_m) / cell_m);
    return c < 0 || c >= cols || r < 0 || r >= rows ? -1 : r * cols + c;
  }
};

FloorGrid BinPoints(const std::vector<core::Vec3>& points_V, const DepthClusterConfig& config) {
  FloorGrid g;
  g.cell_m = config.cell_m;
  g.cols = static_cast<int>(std::ceil(config.max_range_m / config.cell_m));
  g.rows = 2 * g.cols;
  g.y0_m = -config.max_range_m;
  g.count = cv::Mat::zeros(g.rows, g.cols, CV_32S);
  const std::size_t cells = static_cast<std::size_t>(g.rows) * g.cols;
  g.low_m.assign(cells, std::numeric_limits<float>::infinity());
  g.high_m.assign(cells, -std::numeric_limits<float>::infinity());
  g.points.assign(cells, {});
  for (std::size_t i = 0; i < points_V.size(); ++i) {
    const core::Vec3& p = points_V[i];
    if (p.z() < config.floor_clearance_m || p.z() > config.ceiling_cut_m) continue;
    const int cell = g.Cell(p);
    if (cell < 0) continue;
    g.count.at<int>(cell / g.cols, cell % g.cols) += 1;
    g.low_m[cell] = std::min(g.low_m[cell], static_cast<float>(p.z()));
    g.high_m[cell] = std::max(g.high_m[cell], static_cast<float>(p.z()));
    g.points[cell].push_back(static_cast<int>(i));
  }
  return g;
}

// Step 4 for one component: its points when it is person-sized, else none.
std::vector<int> PersonPoints(const FloorGrid& g, const cv::Mat& labels, int label,
                              const cv::Mat& stats, const DepthClusterConfig& config) {
  const double length_m = stats.at<int>(label, cv::CC_STAT_WIDTH) * g.cell_m;
  const double width_m = stats.at<int>(label, cv::CC_STAT_HEIGHT) * g.cell_m;
  if (length_m < config.min_extent_m || length_m > config.max_extent_m ||
      width_m < config.min_extent_m || width_m > config.max_extent_m) {
    return {};
  }
  float low = std::numeric_limits<float>::infinity(), high = -low;
  std::vector<int> indices;
  const int x0 = stats.at<int>(label, cv::CC_STAT_LEFT), y0 = stats.at<int>(label, cv::CC_STAT_TOP);
  for (int r = y0; r < y0 + stats.at<int>(label, cv::CC_STAT_HEIGHT); ++r) {
    for (int c = x0; c < x0 + stats.at<int>(label, cv::CC_STAT_WIDTH); ++c) {
      if (labels.at<int>(r, c) != label) continue;
      const int cell = r * g.cols + c;
      low = std::min(low, g.low_m[cell]);
      high = std::max(high, g.high_m[cell]);
      indices.insert(indices.end(), g.points[cell].begin(), g.points[cell].end());
    }
  }
  const bool person = high >= config.min_height_m && high <= config.max_height_m &&
                      low <= config.max_bottom_m &&
                      static_cast<int>(indices.size()) >= config.min_points;
  if (!person) return {};
  std::sort(indices.begin(), indices.end());
  return indices;
}

}  // namespace

std::vector<Detection> DetectDepthClusters(const DepthCloud& cloud, const core::Transform& X_VR,
                                           const DepthClusterConfig& config) {
  std::vector<core::Vec3> points_V;
  points_V.reserve(cloud.points_R.size());
  for (const core::Vec3& p_R : cloud.points_R) points_V.push_back(X_VR * p_R);
  const FloorGrid grid = BinPoints(points_V, config);
  cv::Mat occupied = grid.count >= config.min_cell_points, labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(occupied, labels, stats, centroids, 8, CV_32S);
  std::vector<Detection> detections;
  for (int label = 1; label < n; ++label) {
    const std::vector<int> indices = PersonPoints(grid, labels, label, stats, config);
    if (indices.empty()) continue;
    std::vector<core::Vec3> person;
    for (int i : indices) person.push_back(cloud.points_R[i]);
    Detection d;
    PointStatistics(person, config.floor_sigma_m, &d.position_R, &d.covariance_R);
    d.score = 1.0;
    d.sources = {cloud.sensor};
    d.exposure_times_s = {cloud.time_s};
    detections.push_back(d);
  }
  return detections;
}

}  // namespace tofir::detector
