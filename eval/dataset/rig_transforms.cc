#include "eval/dataset/rig_transforms.h"

#include <Eigen/Geometry>

namespace tofir::eval {
namespace {

// p_parent = X p_child: translation, unit quaternion (x, y, z, w; w >= 0) and the 4 x 4 matrix
// (row-major).
nlohmann::json Transform(const std::string& parent, const std::string& child,
                         const core::Transform& X) {
  Eigen::Quaterniond q(X.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  nlohmann::json matrix = nlohmann::json::array();
  const Eigen::Matrix4d M = X.matrix();
  for (int r = 0; r < 4; ++r) matrix.push_back({M(r, 0), M(r, 1), M(r, 2), M(r, 3)});
  const core::Vec3 t = X.translation();
  return {{"parent", parent},
          {"child", child},
          {"translation_m", {t.x(), t.y(), t.z()}},
          {"quaternion_xyzw", {q.x(), q.y(), q.z(), q.w()}},
          {"matrix", matrix}};
}

nlohmann::json Transforms(const core::RigCalibration& rig) {
  nlohmann::json list = nlohmann::json::array();
  for (const core::SensorCalibration& s : rig.sensors)
    list.push_back(Transform("rig", s.name, s.X_RS));
  return list;
}

}  // namespace

nlohmann::json RigTransformsJson(const core::RigCalibration& truth,
                                 const core::RigCalibration& believed) {
  return {{"format", "tofir-rig"},
          {"version", kRigTransformsVersion},
          {"convention", "p_parent = matrix * p_child; child frames: x right, y down, z forward"},
          {"true", Transforms(truth)},
          {"believed", Transforms(believed)}};
}

}  // namespace tofir::eval
