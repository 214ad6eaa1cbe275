#include "eval/dataset/calibration_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/core.hpp>

#include "core/error.h"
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

void ExpectSameSensor(const core::SensorCalibration& read, const core::SensorCalibration& written) {
  EXPECT_EQ(read.name, written.name);
  EXPECT_EQ(read.model, written.model);
  const core::CameraIntrinsics& a = read.intrinsics;
  const core::CameraIntrinsics& b = written.intrinsics;
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  // The file holds 16 significant digits (OpenCV writes "%.16e"): 1e-12 is far above that.
  EXPECT_NEAR(a.fx, b.fx, 1e-12);
  EXPECT_NEAR(a.fy, b.fy, 1e-12);
  EXPECT_NEAR(a.cx, b.cx, 1e-12);
  EXPECT_NEAR(a.cy, b.cy, 1e-12);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(a.distortion[i], b.distortion[i], 1e-12) << i;
  EXPECT_LT((read.X_RS.matrix() - written.X_RS.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(read.rate_hz, written.rate_hz);
  EXPECT_NEAR(read.time_offset_s, written.time_offset_s, 1e-15);
}

TEST(CalibrationFile, ReadsBackWhatItWrote) {
  const core::RigCalibration truth = TwoSensorRig();
  core::CalibrationErrorConfig error;
  error.translation_m = core::Vec3(0.02, -0.01, 0.005);
  error.rotation_deg = core::Vec3(0.3, -1, 0.5);
  error.time_s = 0.02;
  const core::RigCalibration believed = core::BelievedCalibration(truth, error);
  const std::string path =
      (testing::TempDir("calibration_file_round_trip") / "calibration.yaml").string();
  WriteCalibrationFile(path, truth, believed);

  for (const auto& [which, written] :
       {std::pair{"true", &truth}, std::pair{"believed", &believed}}) {
    SCOPED_TRACE(which);
    const core::RigCalibration read = ReadCalibrationFile(path, which);
    ASSERT_EQ(read.sensors.size(), 2u);
    ExpectSameSensor(read.sensors[0], written->sensors[0]);
    ExpectSameSensor(read.sensors[1], written->sensors[1]);
  }
  // The believed thermal pose really is the perturbed one (not the truth read twice).
  EXPECT_GT((ReadCalibrationFile(path).sensors[1].X_RS.translation() -
             truth.sensors[1].X_RS.translation())
                .norm(),
            0.02);
}

// A broken file: the message names the file and the key path.
TEST(CalibrationFile, NamesTheFileAndTheBrokenKey) {
  const core::RigCalibration truth = TwoSensorRig();
  const std::string yaml = CalibrationYaml(truth, truth);
  const std::filesystem::path dir = testing::TempDir("calibration_file_broken");
  const auto expect_error = [&](const std::string& text, const std::string& which,
                                const std::string& message) {
    const std::string path = (dir / "calibration.yaml").string();
    std::ofstream(path) << text;
    try {
      ReadCalibrationFile(path, which);
      ADD_FAILURE() << "no error for " << message;
    } catch (const core::Error& e) {
      EXPECT_EQ(std::string(e.what()), path + ": " + message);
    }
  };
  const auto replace_after = [&](const std::string& after, const std::string& from,
                                 const std::string& to) {
    std::string s = yaml;
    const std::size_t at = s.find(from, s.find(after));
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  // The believed ToF K renamed: missing; the true one is still read.
  const std::string no_k = replace_after("believed:", "K:", "Kx:");
  expect_error(no_k, "believed", "believed.tof.K: missing");
  EXPECT_NO_THROW(ReadCalibrationFile((dir / "calibration.yaml").string(), "true"));
  expect_error(replace_after("believed:", "image_width: 176", "image_width: -3"), "believed",
               "believed.tof.image_width: must be a positive integer");
  expect_error(replace_after("true:", "model: flir_a300", "modelx: flir_a300"), "true",
               "true.thermal.model: missing");
  expect_error(replace_after("true:", "rows: 1", "rows: 2"), "true",
               "true.tof.distortion: must be a 1x5 opencv-matrix");
  std::string no_sensors = yaml;
  no_sensors.replace(no_sensors.find("sensors:"), 8, "sensorz:");
  expect_error(no_sensors, "true", "sensors: missing");
}

}  // namespace
}  // namespace tofir::eval
