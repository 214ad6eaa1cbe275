#include "eval/dataset/calibration_file.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "core/scenario.h"
#include "tests/test_util.h"

namespace tofir::eval {
namespace {

core::RigCalibration TwoSensorRig() {
  core::RigCalibration rig;
  core::SensorCalibration tof;
  tof.name = "tof";
  tof.model = "sr4000";
  tof.intrinsics = core::CameraIntrinsics::FromFov(176, 144, 43.6, 34.6);
  tof.X_RS = core::MakeTransform(core::Vec3(0, 0.07, 0), core::Vec3(0, 0, 0));
  tof.rate_hz = 30;
  core::SensorCalibration thermal;
  thermal.name = "thermal";
  thermal.model = "flir_a300";
  thermal.intrinsics = core::CameraIntrinsics::FromFov(320, 240, 25, 18.8);
  thermal.intrinsics.distortion = {-0.1, 0.02, 0.001, -0.002, 0.0};
  thermal.X_RS = core::MakeTransform(core::Vec3(0.01, -0.02, 0.03), core::Vec3(1, 2, 3));
  thermal.rate_hz = 30;
  thermal.time_offset_s = 0.004;
  rig.sensors = {tof, thermal};
  return rig;
}

// Read back with OpenCV's own FileStorage: what other tools will use.
TEST(CalibrationFile, ReadsBackWithCvFileStorage) {
  const core::RigCalibration truth = TwoSensorRig();
  core::CalibrationErrorConfig error;
  error.translation_m = core::Vec3(0.01, 0, 0);
  error.rotation_deg = core::Vec3(0, 0, 0.5);
  error.time_s = 0.01;
  const core::RigCalibration believed = core::BelievedCalibration(truth, error);
  const std::string path = (testing::TempDir("calibration_file") / "calibration.yaml").string();
  WriteCalibrationFile(path, truth, believed);

  cv::FileStorage fs(path, cv::FileStorage::READ);
  ASSERT_TRUE(fs.isOpened());
  std::vector<std::string> names;
  fs["sensors"] >> names;
  EXPECT_EQ(names, (std::vector<std::string>{"tof", "thermal"}));

  const cv::FileNode thermal = fs["true"]["thermal"];
  cv::Mat K, D, R, t;
  thermal["K"] >> K;
  thermal["distortion"] >> D;
  thermal["R"] >> R;
  thermal["t"] >> t;
  EXPECT_EQ(static_cast<int>(thermal["image_width"]), 320);
  EXPECT_EQ(static_cast<std::string>(thermal["model"]), "flir_a300");
  EXPECT_DOUBLE_EQ(K.at<double>(0, 0), truth.sensors[1].intrinsics.fx);
  EXPECT_DOUBLE_EQ(K.at<double>(1, 2), truth.sensors[1].intrinsics.cy);
  EXPECT_DOUBLE_EQ(D.at<double>(0, 3), -0.002);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(R.at<double>(r, c), truth.sensors[1].X_RS.linear()(r, c), 1e-15);
    }
  }
  EXPECT_DOUBLE_EQ(t.at<double>(2, 0), 0.03);

  // The believed thermal pose differs by the error; the reference sensor does not.
  cv::Mat t_believed, t_tof_believed;
  fs["believed"]["thermal"]["t"] >> t_believed;
  fs["believed"]["tof"]["t"] >> t_tof_believed;
  EXPECT_NEAR(t_believed.at<double>(0, 0), 0.02, 1e-15);
  EXPECT_NEAR(t_tof_believed.at<double>(1, 0), 0.07, 1e-15);
  EXPECT_NEAR(static_cast<double>(fs["believed"]["thermal"]["time_offset_s"]), 0.014, 1e-15);
}

}  // namespace
}  // namespace tofir::eval
