#include "detector/ego/scan_matching.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>

#include <Eigen/Eigenvalues>
#include <opencv2/flann.hpp>
#include <opencv2/surface_matching.hpp>
#include <opencv2/surface_matching/ppf_helpers.hpp>

namespace tofir::detector {
namespace {

using KdTree = cv::flann::GenericIndex<cvflann::L2<float>>;

// A normal within 25° of vertical is a floor's or a roof's: it constrains no planar direction,
// and the tilt its noise gives it would pass for a constraint.
constexpr double kFloorNormalZ = 0.9;

// Step 2: a point the sensor at sensor_V read cannot have wrapped when the ray to it meets the
// floor z = 0 nearer than the unambiguous range (0: the sensor does not wrap).
bool CannotHaveWrapped(const core::Vec3& p_V, const core::Vec3& sensor_V,
                       double unambiguous_range_m) {
  if (unambiguous_range_m <= 0) return true;
  const core::Vec3 ray = (p_V - sensor_V).normalized();
  return ray.z() < 0 && sensor_V.z() < unambiguous_range_m * -ray.z();
}

bool NearAPerson(const core::Vec3& p_V, const std::vector<core::Vec3>& people_V,
                 double clearance_m) {
  for (const core::Vec3& person : people_V) {
    if ((p_V - person).head<2>().norm() < clearance_m) return true;
  }
  return false;
}

// Steps 1 to 3: the cloud's points that may be static background, in the vehicle frame.
std::vector<core::Vec3> BackgroundPoints_V(const DepthCloud& cloud,
                                           const std::vector<Detection>& people,
                                           const core::Transform& X_VR, const IcpConfig& config) {
  const core::Vec3 sensor_V = X_VR * cloud.origin_R;
  std::vector<core::Vec3> people_V;
  for (const Detection& d : people) people_V.push_back(X_VR * d.position_R);
  std::vector<core::Vec3> points_V;
  points_V.reserve(cloud.points_R.size());
  for (const core::Vec3& p_R : cloud.points_R) {
    if ((p_R - cloud.origin_R).norm() > config.max_range_m) continue;
    const core::Vec3 p_V = X_VR * p_R;
    if (!CannotHaveWrapped(p_V, sensor_V, cloud.unambiguous_range_m)) continue;
    if (NearAPerson(p_V, people_V, config.person_clearance_m)) continue;
    points_V.push_back(p_V);
  }
  return points_V;
}

// Step 4: the mean of the points in each voxel, in the voxels' lexicographic order (the same
// for any input order of the same points).
std::vector<core::Vec3> VoxelMeans(const std::vector<core::Vec3>& points, double voxel_m) {
  using Key = std::array<int64_t, 3>;
  std::vector<Key> keys(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      keys[i][a] = static_cast<int64_t>(std::floor(points[i][a] / voxel_m));
    }
  }
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });
  std::vector<core::Vec3> means;
  for (std::size_t begin = 0; begin < order.size();) {
    std::size_t end = begin;
    core::Vec3 sum = core::Vec3::Zero();
    while (end < order.size() && keys[order[end]] == keys[order[begin]])
      sum += points[order[end++]];
    means.push_back(sum / static_cast<double>(end - begin));
    begin = end;
  }
  return means;
}

cv::Matx44d ToMatx(const core::Transform& X) {
  cv::Matx44d M = cv::Matx44d::eye();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) M(r, c) = X.matrix()(r, c);
  }
  return M;
}

// What the inlier correspondences of the later scan moved by X_ab say: their share, the RMS
// distance to the scene's tangent planes, and the planar information H (per model point) with
// the radius ρ that scales its yaw.
struct Fit {
  int points = 0;  // the later scan's
  double inlier_fraction = 0;
  double residual_m = 0;
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  double radius_m = 1;
};

// The nearest neighbours come from FLANN's exact single k-d tree, as in OpenCV's ICP.
Fit MeasureFit(const BackgroundScan& earlier, const BackgroundScan& later, const cv::Matx44d& X_ab,
               double match_distance_m) {
  const cv::Mat scene = earlier.points_normals_V.colRange(0, 3).clone();
  KdTree index(scene, cvflann::KDTreeSingleIndexParams(8));
  const cv::Mat moved = cv::ppf_match_3d::transformPCPose(later.points_normals_V, X_ab);
  const cv::Mat query = moved.colRange(0, 3).clone();
  cv::Mat indices(query.rows, 1, CV_32S), distances2(query.rows, 1, CV_32F);
  index.knnSearch(query, indices, distances2, 1, cvflann::SearchParams(32));
  std::vector<std::pair<core::Vec3, core::Vec3>> inliers;  // moved point, scene normal
  double sum2 = 0, radius2 = 0;
  for (int i = 0; i < query.rows; ++i) {
    if (distances2.at<float>(i) > match_distance_m * match_distance_m) continue;
    const float* q = earlier.points_normals_V.ptr<float>(indices.at<int>(i));
    const float* p = query.ptr<float>(i);
    const core::Vec3 p_V(p[0], p[1], p[2]), n(q[3], q[4], q[5]);
    const double d = (p_V - core::Vec3(q[0], q[1], q[2])).dot(n);
    sum2 += d * d;
    radius2 += p_V.head<2>().squaredNorm();
    inliers.emplace_back(p_V, n);
  }
  Fit fit;
  fit.points = query.rows;
  fit.inlier_fraction = static_cast<double>(inliers.size()) / std::max(1, query.rows);
  if (inliers.empty()) return fit;
  fit.residual_m = std::sqrt(sum2 / inliers.size());
  fit.radius_m = std::max(1e-3, std::sqrt(radius2 / inliers.size()));
  for (const auto& [p, n] : inliers) {
    if (std::abs(n.z()) > kFloorNormalZ) continue;
    const Eigen::Vector3d J(n.x(), n.y(), (p.x() * n.y() - p.y() * n.x()) / fit.radius_m);
    fit.information += J * J.transpose();
  }
  fit.information /= query.rows;
  return fit;
}

// ICP's planar correction (x, y, yaw about the earlier frame's origin) kept along the
// constrained eigenvectors of the information only; `constrained` counts them. An eigenvalue
// λ per point gives the standard error residual / √(N λ) along its eigenvector.
Pose2 ConstrainedCorrection(const cv::Matx44d& X_icp, const Fit& fit, const IcpConfig& config,
                            int* constrained) {
  const Eigen::Vector3d delta(X_icp(0, 3), X_icp(1, 3),
                              fit.radius_m * std::atan2(X_icp(1, 0), X_icp(0, 0)));
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(fit.information);
  Eigen::Vector3d kept = Eigen::Vector3d::Zero();
  *constrained = 0;
  for (int i = 0; i < 3; ++i) {
    const double lambda = eigen.eigenvalues()(i);
    if (lambda < config.min_constraint) continue;
    if (fit.residual_m > config.max_sigma_m * std::sqrt(fit.points * lambda)) continue;
    const Eigen::Vector3d v = eigen.eigenvectors().col(i);
    kept += v * v.dot(delta);
    ++*constrained;
  }
  return {0, kept.x(), kept.y(), kept.z() / fit.radius_m};
}

ScanMatch Refused(const std::string& why) {
  ScanMatch m;
  m.refusal = why;
  return m;
}

}  // namespace

BackgroundScan PrepareScan(const DepthCloud& cloud, const std::vector<Detection>& people,
                           const core::Transform& X_VR, const IcpConfig& config) {
  BackgroundScan scan;
  scan.time_s = cloud.time_s;
  scan.points_normals_V = cv::Mat(0, 6, CV_32F);
  const std::vector<core::Vec3> kept =
      VoxelMeans(BackgroundPoints_V(cloud, people, X_VR, config), config.voxel_m);
  if (static_cast<int>(kept.size()) < std::max(kMinScanPoints, config.normal_neighbours + 1)) {
    return scan;
  }
  cv::Mat points(static_cast<int>(kept.size()), 3, CV_32F);
  for (int i = 0; i < points.rows; ++i) {
    for (int a = 0; a < 3; ++a) points.at<float>(i, a) = static_cast<float>(kept[i][a]);
  }
  const core::Vec3 sensor_V = X_VR * cloud.origin_R;
  cv::ppf_match_3d::computeNormalsPC3d(
      points, scan.points_normals_V, config.normal_neighbours, true,
      cv::Vec3f(static_cast<float>(sensor_V.x()), static_cast<float>(sensor_V.y()),
                static_cast<float>(sensor_V.z())));
  return scan;
}

ScanMatch MatchScans(const BackgroundScan& earlier, const BackgroundScan& later,
                     const Pose2& initial, const IcpConfig& config) {
  if (earlier.points_normals_V.rows < kMinScanPoints ||
      later.points_normals_V.rows < kMinScanPoints) {
    return Refused("too few points");
  }
  // ICP moves the later scan, already moved by the odometry's increment, onto the earlier one.
  const cv::Matx44d X_initial = ToMatx(initial.X_OV());
  const cv::Mat model = cv::ppf_match_3d::transformPCPose(later.points_normals_V, X_initial);
  cv::ppf_match_3d::ICP icp(config.iterations, static_cast<float>(config.tolerance),
                            static_cast<float>(config.rejection_scale), config.levels);
  double icp_residual = 0;
  cv::Matx44d X_icp = cv::Matx44d::eye();
  try {
    icp.registerModelToScene(model, earlier.points_normals_V, icp_residual, X_icp);
  } catch (const cv::Exception& e) {
    return Refused(std::string("ICP failed: ") + e.what());
  }
  const Fit fit = MeasureFit(earlier, later, X_icp * X_initial, config.match_distance_m);
  ScanMatch m;
  m.inlier_fraction = fit.inlier_fraction;
  m.residual_m = fit.residual_m;
  const Pose2 correction = ConstrainedCorrection(X_icp, fit, config, &m.constrained);
  m.motion = Compose(correction, initial);
  if (fit.inlier_fraction < config.min_inlier_fraction) {
    m.refusal = "too few inliers";
  } else if (fit.residual_m > config.max_residual_m) {
    m.refusal = "residual too large";
  } else if (m.constrained == 0) {
    m.refusal = "no planar direction constrained";
  } else if (std::hypot(correction.x_m, correction.y_m) > config.max_correction_m ||
             std::abs(correction.yaw_rad) > core::DegToRad(config.max_correction_deg)) {
    m.refusal = "correction to the odometry too large";
  }
  m.accepted = m.refusal.empty();
  return m;
}

}  // namespace tofir::detector
