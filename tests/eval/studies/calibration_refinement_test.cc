// RefineCalibration on a dataset folder of the analytic board scene
// (tests/detector/registration/synthetic_boards.h) written in the layout of docs/dataset.md: the
// refined calibration file, the copied truth, and the errors on bad input.
#include "eval/studies/calibration_refinement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "core/scenario.h"
#include "eval/dataset/calibration_file.h"
#include "tests/detector/registration/synthetic_boards.h"
#include "tests/test_util.h"

namespace tofir::eval {
namespace {
namespace fs = std::filesystem;

// The rig of mine_default.yaml: both cameras look along the rig's x, the ToF 7 cm to the left.
core::RigCalibration TrueRig() {
  core::RigCalibration rig;
  core::SensorCalibration tof;
  tof.name = "tof";
  tof.model = "sr4000";
  tof.intrinsics = detector::ToFIntrinsics();
  tof.X_RS.linear() = core::R_BodyCamera();
  tof.X_RS.translation() = core::Vec3(0, 0.07, 0);
  tof.rate_hz = 30;
  core::SensorCalibration thermal = tof;
  thermal.name = "thermal";
  thermal.model = "flir_a300";
  thermal.intrinsics = detector::ThermalIntrinsics();
  thermal.X_RS.translation() = core::Vec3::Zero();
  rig.sensors = {tof, thermal};
  return rig;
}

core::Transform ThermalInToF(const core::RigCalibration& rig) {
  return rig.Find("tof")->X_RS.inverse() * rig.Find("thermal")->X_RS;
}

void WriteU16(const fs::path& path, const core::ImageF& image, double scale) {
  cv::Mat m(image.height(), image.width(), CV_16U);
  for (int y = 0; y < m.rows; ++y) {
    for (int x = 0; x < m.cols; ++x) {
      const float v = image.at(x, y);
      m.at<uint16_t>(y, x) = std::isfinite(v) ? static_cast<uint16_t>(std::lround(v * scale)) : 0;
    }
  }
  ASSERT_TRUE(cv::imwrite(path.string(), m));
}

// Frame k: labels.json, calibration.yaml, tof_{depth_mm,confidence,amplitude}.png, thermal_cK.png.
void WriteFrame(const fs::path& dir, int k, const core::RigCalibration& truth,
                const core::RigCalibration& believed, bool thermal = true) {
  fs::create_directories(dir);
  std::ofstream(dir / "labels.json") << nlohmann::json{{"frame", k}, {"scenario", "boards"}};
  WriteCalibrationFile((dir / "calibration.yaml").string(), truth, believed);
  const std::vector<detector::Board> boards = detector::RandomBoards(23, k);
  const detector::ToFMeasurements tof = detector::RenderToF(boards);
  core::ImageF depth(tof.points_C.width(), tof.points_C.height());
  for (int y = 0; y < depth.height(); ++y) {
    for (int x = 0; x < depth.width(); ++x) depth.at(x, y) = tof.points_C.at(x, y, 2);
  }
  WriteU16(dir / "tof_depth_mm.png", depth, 1000);
  WriteU16(dir / "tof_confidence.png", tof.confidence, 65535);
  WriteU16(dir / "tof_amplitude.png", tof.amplitude, 1);
  if (thermal) {
    WriteU16(dir / "thermal_cK.png", detector::RenderThermal(boards, ThermalInToF(truth)), 100);
  }
}

core::RigCalibration Believed(const core::RigCalibration& truth) {
  core::CalibrationErrorConfig error;
  error.translation_m = core::Vec3(0, 0.02, 0);  // rig y: across the optical axis
  error.rotation_deg = core::Vec3(0, 1, 0);      // about the camera's y: a horizontal shift
  return core::BelievedCalibration(truth, error);
}

fs::path WriteDataset(const std::string& name, int frames) {
  const fs::path root = testing::TempDir(name);
  const core::RigCalibration truth = TrueRig();
  for (int k = 0; k < frames; ++k) {
    WriteFrame(root / "frames" / cv::format("%06d", k), k, truth, Believed(truth));
  }
  return root;
}

CalibrationRefinementOptions Options(const fs::path& data) {
  CalibrationRefinementOptions o;
  o.data_dir = data.string();
  o.progress = false;
  o.refinement.threads = 2;
  return o;
}

TEST(RefineCalibration, RecoversTheInjectedErrorAndWritesTheCalibrationLayout) {
  const fs::path data = WriteDataset("refine_calibration", 8);
  CalibrationRefinementOptions options = Options(data);
  options.refinement.parameters = detector::RefinedParameters::kAll;
  const CalibrationRefinement r = RefineCalibration(options);
  EXPECT_EQ(r.frames_used, 8);
  EXPECT_TRUE(r.result.improved);

  const ExtrinsicError before = ExtrinsicErrorOf(r.believed, r.truth, "tof", "thermal");
  const ExtrinsicError after = ExtrinsicErrorOf(r.refined, r.truth, "tof", "thermal");
  EXPECT_NEAR(before.translation_m.norm(), 0.02, 1e-9);
  EXPECT_NEAR(before.rotation_deg, 1.0, 1e-9);
  // Tolerances of tests/detector/registration/extrinsic_refinement_test.cc.
  EXPECT_LT(std::hypot(after.translation_m.x(), after.translation_m.y()), 0.002);
  EXPECT_LT(std::abs(after.translation_m.z()), 0.006);
  EXPECT_LT(after.rotation_deg, 0.1);

  // The file: `true` copied, `believed` refined (the ToF, the reference, unchanged).
  const fs::path out = data / "refined.yaml";
  WriteCalibrationFile(out.string(), r.truth, r.refined);
  const core::RigCalibration read_true = ReadCalibrationFile(out.string(), "true");
  const core::RigCalibration read_believed = ReadCalibrationFile(out.string(), "believed");
  EXPECT_TRUE(read_true.Find("thermal")->X_RS.isApprox(TrueRig().Find("thermal")->X_RS, 1e-12));
  EXPECT_TRUE(read_believed.Find("tof")->X_RS.isApprox(r.believed.Find("tof")->X_RS, 1e-12));
  EXPECT_TRUE(read_believed.Find("thermal")->X_RS.isApprox(r.refined.Find("thermal")->X_RS, 1e-12));

  const nlohmann::json summary = RefinementSummary(r, options);
  EXPECT_EQ(summary["frames"]["used"], 8);
  EXPECT_EQ(summary["parameters"], "all");
  EXPECT_GT(summary["objective"]["after"].get<double>(),
            summary["objective"]["before"].get<double>());
  EXPECT_NEAR(summary["vs_true"]["refined"]["rotation_deg"].get<double>(), after.rotation_deg,
              1e-12);
}

TEST(RefineCalibration, RotationOnlyKeepsTheBelievedTranslation) {
  const fs::path data = WriteDataset("refine_calibration_rotation", 4);
  const CalibrationRefinement r = RefineCalibration(Options(data));  // the default: rotation
  EXPECT_EQ(r.result.correction.translation_m, core::Vec3::Zero());
  EXPECT_TRUE(r.refined.Find("thermal")->X_RS.translation().isApprox(
      r.believed.Find("thermal")->X_RS.translation(), 1e-12));
}

// The message of the core::Error that RefineCalibration throws, or "" when it does not.
std::string ErrorOf(const CalibrationRefinementOptions& options) {
  try {
    RefineCalibration(options);
  } catch (const core::Error& e) {
    return e.what();
  }
  return "";
}

TEST(RefineCalibration, BadInputIsAnErrorNamingTheFile) {
  EXPECT_NE(ErrorOf(Options("/no/such/folder")).find("/no/such/folder"), std::string::npos);

  // Frames that believe different calibrations.
  const fs::path mixed = testing::TempDir("refine_calibration_mixed");
  const core::RigCalibration truth = TrueRig();
  WriteFrame(mixed / "frames" / "000000", 0, truth, Believed(truth));
  WriteFrame(mixed / "frames" / "000001", 1, truth, truth);
  EXPECT_NE(ErrorOf(Options(mixed)).find("000001/calibration.yaml: believed.thermal differs"),
            std::string::npos)
      << ErrorOf(Options(mixed));

  // No thermal images.
  const fs::path no_thermal = testing::TempDir("refine_calibration_no_thermal");
  WriteFrame(no_thermal / "frames" / "000000", 0, truth, Believed(truth), false);
  EXPECT_NE(ErrorOf(Options(no_thermal)).find("no frame has a thermal image"), std::string::npos);

  // A sensor the calibration lacks.
  CalibrationRefinementOptions other = Options(no_thermal);
  other.thermal_sensor = "lwir";
  EXPECT_NE(ErrorOf(other).find("believed.lwir: missing"), std::string::npos) << ErrorOf(other);
}

}  // namespace
}  // namespace tofir::eval
