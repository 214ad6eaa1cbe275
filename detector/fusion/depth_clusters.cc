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

// The occupancy grid of step 2: x and y in ±max_range_m of the rear axle (a rig may look ahead
// or behind); each kept point's cell (-1: dropped).
struct FloorGrid {
  int cols = 0, rows = 0;
  cv::Mat count;  // CV_32S points per cell
  std::vector<int> cell_of_point;
};

FloorGrid BinPoints(const std::vector<core::Vec3>& points_V, const DepthClusterConfig& config) {
  FloorGrid g;
  g.cols = 2 * static_cast<int>(std::ceil(config.max_range_m / config.cell_m));
  g.rows = g.cols;
  g.count = cv::Mat::zeros(g.rows, g.cols, CV_32S);
  g.cell_of_point.assign(points_V.size(), -1);
  for (std::size_t i = 0; i < points_V.size(); ++i) {
    const core::Vec3& p = points_V[i];
    if (p.z() < config.floor_clearance_m || p.z() > config.ceiling_cut_m) continue;
    const int c = static_cast<int>(std::floor((p.x() + config.max_range_m) / config.cell_m));
    const int r = static_cast<int>(std::floor((p.y() + config.max_range_m) / config.cell_m));
    if (c < 0 || c >= g.cols || r < 0 || r >= g.rows) continue;
    g.count.at<int>(r, c) += 1;
    g.cell_of_point[i] = r * g.cols + c;
  }
  return g;
}

// One component's points (ascending) and their lowest and highest z.
struct Component {
  std::vector<int> points;
  float low_m = std::numeric_limits<float>::infinity();
  float high_m = -std::numeric_limits<float>::infinity();
};

std::vector<Component> Components(const std::vector<core::Vec3>& points_V, const FloorGrid& g,
                                  const cv::Mat& labels, int count) {
  std::vector<Component> components(count);
  for (std::size_t i = 0; i < points_V.size(); ++i) {
    if (g.cell_of_point[i] < 0) continue;
    const int label = labels.at<int>(g.cell_of_point[i] / g.cols, g.cell_of_point[i] % g.cols);
    if (label == 0) continue;  // a cell with too few points
    Component& c = components[label];
    c.points.push_back(static_cast<int>(i));
    c.low_m = std::min(c.low_m, static_cast<float>(points_V[i].z()));
    c.high_m = std::max(c.high_m, static_cast<float>(points_V[i].z()));
  }
  return components;
}

// Step 4: whether a component is person-sized.
bool PersonSized(const Component& c, const cv::Mat& stats, int label,
                 const DepthClusterConfig& config) {
  const double length_m = stats.at<int>(label, cv::CC_STAT_WIDTH) * config.cell_m;
  const double width_m = stats.at<int>(label, cv::CC_STAT_HEIGHT) * config.cell_m;
  return length_m >= config.min_extent_m && length_m <= config.max_extent_m &&
         width_m >= config.min_extent_m && width_m <= config.max_extent_m &&
         c.high_m >= config.min_height_m && c.high_m <= config.max_height_m &&
         c.low_m <= config.max_bottom_m && static_cast<int>(c.points.size()) >= config.min_points;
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
  const std::vector<Component> components = Components(points_V, grid, labels, n);
  std::vector<Detection> detections;
  for (int label = 1; label < n; ++label) {
    if (!PersonSized(components[label], stats, label, config)) continue;
    std::vector<core::Vec3> person;
    for (int i : components[label].points) person.push_back(cloud.points_R[i]);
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
