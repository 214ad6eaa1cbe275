#include "eval/export/rig_messages.h"

#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "eval/export/sensor_messages.h"
#include "io/atomic_file.h"

namespace tofir::eval {
namespace {

io::ros2::Quaternion QuaternionOf(const core::Mat3& R) {
  const Eigen::Quaterniond q(R);
  return {q.x(), q.y(), q.z(), q.w()};
}

io::ros2::Vector3 VectorOf(const core::Vec3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

io::ros2::TransformStamped TransformOf(const core::Transform& X_parent_child,
                                       const std::string& parent, const std::string& child) {
  io::ros2::TransformStamped t;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.translation = VectorOf(X_parent_child.translation());
  t.rotation = QuaternionOf(X_parent_child.linear());
  return t;
}

io::ros2::TFMessage RigTransforms(const core::RigCalibration& calibration) {
  io::ros2::TFMessage tf;
  for (const core::SensorCalibration& s : calibration.sensors) {
    tf.transforms.push_back(TransformOf(s.X_RS, kRigFrame, OpticalFrame(s.name)));
  }
  return tf;
}

core::Transform RigInWorld(const std::string& frame_dir) {
  const std::string path = (std::filesystem::path(frame_dir) / "labels.json").string();
  try {
    const nlohmann::json rig = nlohmann::json::parse(io::ReadFileText(path)).at("rig_in_world");
    const auto t = rig.at("t_m").get<std::vector<double>>();
    const auto rpy = rig.at("rpy_deg").get<std::vector<double>>();
    if (t.size() != 3 || rpy.size() != 3) throw core::Error("");
    return core::MakeTransform(core::Vec3(t[0], t[1], t[2]), core::Vec3(rpy[0], rpy[1], rpy[2]));
  } catch (const std::exception&) {
    throw core::Error(core::Location{path, 0, 0},
                      "rig_in_world must hold t_m and rpy_deg, three numbers each");
  }
}

io::ros2::Odometry RigOdometry(const std::vector<core::Transform>& X_WR,
                               const std::vector<double>& times_s, std::size_t at) {
  const std::size_t a = at == 0 ? 0 : at - 1;
  const std::size_t b = at + 1 == X_WR.size() ? at : at + 1;
  const double dt = times_s[b] - times_s[a];
  if (!(dt > 0)) throw core::Error("odometry needs two poses at increasing times");
  const core::Mat3& R = X_WR[at].linear();
  const core::Vec3 v_W = (X_WR[b].translation() - X_WR[a].translation()) / dt;
  // The rotation from pose a to pose b in the rig frame, as a rate.
  const Eigen::AngleAxisd turn(X_WR[a].linear().transpose() * X_WR[b].linear());

  io::ros2::Odometry odom;
  odom.header.frame_id = kWorldFrame;
  odom.child_frame_id = kRigFrame;
  odom.position = VectorOf(X_WR[at].translation());
  odom.orientation = QuaternionOf(R);
  odom.linear = VectorOf(R.transpose() * v_W);
  odom.angular = VectorOf(turn.axis() * turn.angle() / dt);
  return odom;
}

}  // namespace tofir::eval
