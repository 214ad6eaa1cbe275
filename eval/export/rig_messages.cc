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

// A labels.json pose {"t_m": [x, y, z], "rpy_deg": [roll, pitch, yaw]}; throws on any other.
core::Transform PoseOf(const nlohmann::json& pose) {
  const auto t = pose.at("t_m").get<std::vector<double>>();
  const auto rpy = pose.at("rpy_deg").get<std::vector<double>>();
  if (t.size() != 3 || rpy.size() != 3) throw core::Error("");
  return core::MakeTransform(core::Vec3(t[0], t[1], t[2]), core::Vec3(rpy[0], rpy[1], rpy[2]));
}

// labels[key] as a pose; core::Error naming the file and key.
core::Transform PoseAt(const nlohmann::json& labels, const char* key, const std::string& path) {
  try {
    return PoseOf(labels.at(key));
  } catch (const std::exception&) {
    throw core::Error(core::Location{path, 0, 0},
                      std::string(key) + " must hold t_m and rpy_deg, three numbers each");
  }
}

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

FramePoses ReadFramePoses(const std::string& frame_dir) {
  const std::string path = (std::filesystem::path(frame_dir) / "labels.json").string();
  nlohmann::json labels;
  try {
    labels = nlohmann::json::parse(io::ReadFileText(path));
  } catch (const nlohmann::json::exception& e) {
    throw core::Error(core::Location{path, 0, 0}, std::string("not valid JSON: ") + e.what());
  }
  FramePoses poses;
  poses.X_WR = PoseAt(labels, "rig_in_world", path);
  const std::string mount = labels.value("rig_mount", std::string());
  if (mount != "vehicle" && mount != "world") {
    throw core::Error(core::Location{path, 0, 0},
                      "rig_mount must be 'vehicle' or 'world' (a labels.json of tofir before "
                      "rig_mount: write the folder again)");
  }
  if (labels.contains("vehicle_in_world") || mount == "vehicle") {
    poses.X_WV = PoseAt(labels, "vehicle_in_world", path);
  }
  if (mount == "vehicle") poses.X_VR = PoseAt(labels, "rig_in_vehicle", path);
  return poses;
}

io::ros2::TFMessage StaticTransforms(const FramePoses& poses,
                                     const core::RigCalibration& calibration) {
  io::ros2::TFMessage tf;
  tf.transforms.push_back(poses.X_VR ? TransformOf(*poses.X_VR, kVehicleFrame, kRigFrame)
                                     : TransformOf(poses.X_WR, kWorldFrame, kRigFrame));
  for (const core::SensorCalibration& s : calibration.sensors) {
    tf.transforms.push_back(TransformOf(s.X_RS, kRigFrame, OpticalFrame(s.name)));
  }
  return tf;
}

io::ros2::Odometry BodyOdometry(const std::vector<core::Transform>& X_WB,
                                const std::vector<double>& times_s, std::size_t at,
                                const std::string& child) {
  const std::size_t a = at == 0 ? 0 : at - 1;
  const std::size_t b = at + 1 == X_WB.size() ? at : at + 1;
  const double dt = times_s[b] - times_s[a];
  if (!(dt > 0)) throw core::Error("odometry needs two poses at increasing times");
  const core::Mat3& R = X_WB[at].linear();
  const core::Vec3 v_W = (X_WB[b].translation() - X_WB[a].translation()) / dt;
  // The rotation from pose a to pose b in the body frame, as a rate.
  const Eigen::AngleAxisd turn(X_WB[a].linear().transpose() * X_WB[b].linear());

  io::ros2::Odometry odom;
  odom.header.frame_id = kWorldFrame;
  odom.child_frame_id = child;
  odom.position = VectorOf(X_WB[at].translation());
  odom.orientation = QuaternionOf(R);
  odom.linear = VectorOf(R.transpose() * v_W);
  odom.angular = VectorOf(turn.axis() * turn.angle() / dt);
  return odom;
}

}  // namespace tofir::eval
