#include "detector/fusion/ground_plane_ranging.h"

#include <cmath>

namespace tofir::detector {
namespace {

constexpr double kBodyCentreHeight_m = 0.9;

// Where the ray through `pixel` meets the floor z = 0, in the vehicle frame.
std::optional<core::Vec3> FloorPoint(const core::Vec2& pixel,
                                     const core::SensorCalibration& thermal,
                                     const core::Transform& X_VR) {
  const core::Transform X_VT = X_VR * thermal.X_RS;
  const core::Vec3 origin = X_VT.translation();
  const core::Vec3 ray = X_VT.linear() * thermal.intrinsics.RayDirection(pixel);
  if (ray.z() >= -1e-9 || origin.z() <= 0) return std::nullopt;
  return origin + ray * (-origin.z() / ray.z());
}

}  // namespace

void GroundRangingConfig::Validate() const {
  core::ValidateConfigOrThrow(*this, "detector.thermal_ranging");
}

std::optional<double> FootPointRange_m(const ThermalDetection& roi,
                                       const core::SensorCalibration& thermal,
                                       const core::Transform& X_VR) {
  if (roi.box.y + roi.box.height >= thermal.intrinsics.height) return std::nullopt;
  const double u = roi.box.x + 0.5 * (roi.box.width - 1);
  const double v = roi.box.y + roi.box.height - 0.5;
  const std::optional<core::Vec3> foot = FloorPoint({u, v}, thermal, X_VR);
  if (!foot) return std::nullopt;
  return (X_VR.inverse() * *foot).head<2>().norm();
}

std::optional<Detection> RangeFromFootPoint(const ThermalDetection& roi, double time_s,
                                            const core::SensorCalibration& thermal,
                                            const core::Transform& X_VR,
                                            const GroundRangingConfig& config) {
  if (!roi.person || roi.box.y + roi.box.height >= thermal.intrinsics.height) return std::nullopt;
  // The bottom edge of the box's lowest pixel row, and the rows above and below it.
  const double u = roi.box.x + 0.5 * (roi.box.width - 1);
  const double v = roi.box.y + roi.box.height - 0.5;
  const std::optional<core::Vec3> foot = FloorPoint({u, v}, thermal, X_VR);
  const std::optional<core::Vec3> near = FloorPoint({u, v + config.foot_sigma_px}, thermal, X_VR);
  const std::optional<core::Vec3> far = FloorPoint({u, v - config.foot_sigma_px}, thermal, X_VR);
  if (!foot || !near || foot->head<2>().norm() > config.max_range_m) return std::nullopt;
  // Along the ray: half the spread of the floor points of the two rows (the far row may miss
  // the floor: then the spread to the foot point, doubled); across: half the box width.
  const core::Vec3 along = far ? core::Vec3((*far - *near) * 0.5) : core::Vec3(*foot - *near);
  const double range_m = (*foot - X_VR * thermal.X_RS.translation()).norm();
  const double across_m = 0.5 * roi.box.width * range_m / thermal.intrinsics.fx;
  Eigen::Vector2d axis = along.head<2>();
  const double sigma_along = std::max(axis.norm(), 1e-3);
  axis = axis.norm() > 0 ? axis.normalized() : Eigen::Vector2d(1, 0);
  const Eigen::Vector2d side(-axis.y(), axis.x());
  core::Mat3 cov_V = core::Mat3::Zero();
  cov_V.topLeftCorner<2, 2>() = sigma_along * sigma_along * axis * axis.transpose() +
                                across_m * across_m * side * side.transpose();
  cov_V(2, 2) = kBodyCentreHeight_m * kBodyCentreHeight_m / 4;
  Detection d;
  const core::Transform X_RV = X_VR.inverse();
  d.position_R = X_RV * (*foot + core::Vec3(0, 0, kBodyCentreHeight_m));
  d.covariance_R = X_RV.linear() * cov_V * X_RV.linear().transpose();
  d.score = roi.score;
  d.sources = {thermal.name};
  d.exposure_times_s = {time_s};
  d.boxes.push_back({thermal.name, roi.box.x, roi.box.y, roi.box.width, roi.box.height});
  return d;
}

}  // namespace tofir::detector
