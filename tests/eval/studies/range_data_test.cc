#include "eval/studies/range_data.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "core/scenario.h"
#include "eval/dataset/calibration_file.h"
#include "eval/run/scenario_session.h"
#include "tests/test_util.h"

namespace tofir::eval {
namespace {
namespace fs = std::filesystem;

// An analytic scene: a floor, a wall whose face is 4.000 m ahead of the world-mounted rig
// (perpendicular to the cameras' optical axes, which point along the rig's x), one person facing
// the rig 2.5 m ahead, the default ToF and thermal cameras. Air at 30 C keeps every surface of
// the person within a few kelvin of skin temperature (docs/thermal.md "Surface temperature").
constexpr char kScene[] = R"(name: range_data_test
seed: 5
duration_s: 1
world:
  type: primitives
  air_temperature_c: 30
  objects:
    - name: floor
      shape: box
      size_m: [10, 8, 0.1]
      pose_m: [3, 0, -0.05]
      material: concrete
      temperature_c: 20
    - name: wall
      shape: box
      size_m: [0.1, 8, 4]
      pose_m: [4.05, 0, 2]
      material: concrete
      temperature_c: 20
people:
  - name: facing
    start_m: [2.5, 0.3, 0]
    pose: standing
    heading_deg: 180
    clothing: overalls
    hard_hat: false
rig:
  mount: world
  pose_m: [0, 0, 1.2]
  sensors:
    - name: tof
      model: sr4000
      rate_hz: 30
      pose_m: [0, 0.07, 0]
    - name: thermal
      model: flir_a300
      rate_hz: 30
)";

constexpr double kWallX_m = 4.0;

// Renders the scene's frame at t = 0 into a fresh folder with the project's frame writer.
fs::path RenderFrame(const std::string& name) {
  const fs::path dir = testing::TempDir(name) / "frame";
  ScenarioSession session(core::LoadScenarioString(kScene, "range_data_test.yaml"));
  session.WriteFrame(0.0, 0, dir.string(), 2);
  return dir;
}

cv::Mat ReadMatrix(const cv::FileNode& node) {
  cv::Mat m;
  node >> m;
  return m;
}

double Median(std::vector<double> v) {
  EXPECT_FALSE(v.empty());
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Each test renders its own frame into a folder named after it: ctest runs the tests of a
// binary in parallel processes.
class RangeDataTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = RenderFrame(std::string("range_data_") +
                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    frame_ = std::make_unique<RangeFrameData>(LoadRangeFrame(dir_.string()));
  }
  fs::path dir_;
  std::unique_ptr<RangeFrameData> frame_;
};

TEST_F(RangeDataTest, ReadsTheFrameKeysAndTheBelievedCalibration) {
  const RangeFrameData& f = *frame_;
  EXPECT_EQ(f.scenario, "range_data_test");
  EXPECT_EQ(f.frame_index, 0);
  EXPECT_EQ(f.tof.model, "sr4000");
  EXPECT_EQ(f.points_C.width(), f.tof.intrinsics.width);
  EXPECT_EQ(f.points_C.height(), f.tof.intrinsics.height);
  EXPECT_EQ(f.points_C.channels(), 3);
  ASSERT_TRUE(f.thermal.has_value());
  EXPECT_EQ(f.thermal->model, "flir_a300");
  EXPECT_EQ(f.thermal_frame.mode, core::ThermalMode::kRadiometric);
  EXPECT_EQ(f.thermal_frame.temperature_K.width(), f.thermal->intrinsics.width);
  EXPECT_TRUE(f.thermal_frame.counts.empty());  // not in a radiometric frame's files
  EXPECT_NEAR(f.tof.X_RS.translation().y(), 0.07, 1e-12);
  EXPECT_EQ(ListRangeFrames(dir_.string()), std::vector<std::string>{dir_.string()});
}

// The points against an independent back-projection: OpenCV's undistortPoints of every pixel
// centre with K and distortion read by cv::FileStorage, times the depth of the PNG.
TEST_F(RangeDataTest, PointsAreTheDepthBackProjectedAsOpenCvDoes) {
  const RangeFrameData& f = *frame_;
  cv::FileStorage fs((dir_ / "calibration.yaml").string(), cv::FileStorage::READ);
  const cv::Mat K = ReadMatrix(fs["believed"]["tof"]["K"]);
  const cv::Mat D = ReadMatrix(fs["believed"]["tof"]["distortion"]);
  const cv::Mat depth = cv::imread((dir_ / "tof_depth_mm.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(depth.type(), CV_16U);
  std::vector<cv::Point2d> pixels, normalised;
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) pixels.emplace_back(x, y);
  }
  // Converged iteration (the default stops after 5 steps), as core's Undistort.
  cv::undistortPoints(
      pixels, normalised, K, D, cv::noArray(), cv::noArray(),
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-14));
  int valid = 0;
  double worst = 0;
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      const uint16_t z_mm = depth.at<uint16_t>(y, x);
      if (z_mm == 0) {
        EXPECT_TRUE(std::isnan(f.points_C.at(x, y, 2))) << x << "," << y;
        continue;
      }
      ++valid;
      const cv::Point2d n = normalised[static_cast<std::size_t>(y) * depth.cols + x];
      const double z = z_mm * 1e-3;
      const double expected[3] = {z * n.x, z * n.y, z};
      for (int c = 0; c < 3; ++c)
        worst = std::max(worst, std::abs(f.points_C.at(x, y, c) - expected[c]));
    }
  }
  EXPECT_GT(valid, depth.rows * depth.cols / 2);
  // Float storage of coordinates up to ~5 m: 5 m x 2^-24 = 3e-7 m.
  EXPECT_LT(worst, 1e-6);
}

// The wall's points lie on its plane x_R = 4 m (rig frame, through the believed pose).
TEST_F(RangeDataTest, WallPointsLieOnTheWall) {
  const RangeFrameData& f = *frame_;
  const cv::Mat gt_depth =
      cv::imread((dir_ / "gt" / "tof_depth_mm.png").string(), cv::IMREAD_UNCHANGED);
  std::vector<double> x_R;
  for (int y = 0; y < gt_depth.rows; ++y) {
    for (int x = 0; x < gt_depth.cols; ++x) {
      if (gt_depth.at<uint16_t>(y, x) != 4000 || std::isnan(f.points_C.at(x, y, 2))) continue;
      const core::Vec3 p_C(f.points_C.at(x, y, 0), f.points_C.at(x, y, 1), f.points_C.at(x, y, 2));
      x_R.push_back((f.tof.X_RS * p_C).x());
    }
  }
  ASSERT_GT(x_R.size(), 1000u);
  const double median = Median(x_R);
  std::vector<double> deviation;
  for (double v : x_R) deviation.push_back(std::abs(v - median));
  const double mad_m = Median(deviation);
  std::printf("wall: %zu pixels, median x_R %.4f m, MAD %.4f m\n", x_R.size(), median, mad_m);
  // The median of ~2e4 pixels with a spread of ~2 cm has a standard error of ~0.2 mm and the
  // depth PNG rounds to 1 mm; 1 cm is the SR4000's specified absolute accuracy (MESA Imaging
  // SR4000 data sheet: +-1 cm), room for the ToF model's systematic errors (multipath).
  EXPECT_NEAR(median, kWallX_m, 0.01);
}

// Person pixels: the people of labels.json, at the pixels of gt/tof_instance.png.
TEST_F(RangeDataTest, PersonPixelsAreThoseOfTheInstanceImage) {
  const RangeFrameData& f = *frame_;
  ASSERT_EQ(f.people.size(), 1u);
  EXPECT_EQ(f.people[0].instance_id, 1000);  // docs/dataset.md "Instance ids": 1000 + index
  EXPECT_EQ(f.people[0].name, "facing");
  EXPECT_EQ(f.people[0].pose, "standing");
  const cv::Mat instance =
      cv::imread((dir_ / "gt" / "tof_instance.png").string(), cv::IMREAD_UNCHANGED);
  const core::Image<int> person = PersonOfPixel(f);
  ASSERT_EQ(person.width(), instance.cols);
  ASSERT_EQ(person.height(), instance.rows);
  int pixels = 0;
  for (int y = 0; y < instance.rows; ++y) {
    for (int x = 0; x < instance.cols; ++x) {
      const bool is_person = instance.at<uint16_t>(y, x) == 1000;
      EXPECT_EQ(person.at(x, y), is_person ? 0 : -1) << x << "," << y;
      pixels += is_person;
    }
  }
  EXPECT_GT(pixels, 300);
}

// The person's rig-frame position, taken to the world with the rig pose of labels.json, is where
// the scenario stands them: at start_m, the box centre about half the 1.75 m default height up.
TEST_F(RangeDataTest, PersonPositionIsWhereTheScenarioPutThem) {
  nlohmann::json labels;
  std::ifstream(dir_ / "labels.json") >> labels;
  const auto& rig = labels["rig_in_world"];
  const core::Transform X_WR =
      core::MakeTransform(core::Vec3(rig["t_m"][0], rig["t_m"][1], rig["t_m"][2]),
                          core::Vec3(rig["rpy_deg"][0], rig["rpy_deg"][1], rig["rpy_deg"][2]));
  const core::Vec3 p_W = X_WR * frame_->people[0].position_R;
  std::printf("person box centre in the world: %.3f %.3f %.3f m\n", p_W.x(), p_W.y(), p_W.z());
  // A standing body's box is centred on its feet to within half a body depth (~0.15 m).
  EXPECT_NEAR(p_W.x(), 2.5, 0.15);
  EXPECT_NEAR(p_W.y(), 0.3, 0.15);
  EXPECT_NEAR(p_W.z(), 1.75 / 2, 0.1);
}

// The person's view in the ToF image, as labels.json gives it. The SR4000's view (43.6 deg
// vertically) from 1.2 m ends 1.2 - 2.4 tan(21.8 deg) = 0.24 m above the floor at the person's
// front: the feet are cut off, so the box touches the bottom border.
TEST_F(RangeDataTest, PersonViewFactsAreThoseOfTheLabels) {
  nlohmann::json labels;
  std::ifstream(dir_ / "labels.json") >> labels;
  const nlohmann::json& view = labels["people"][0]["sensors"]["tof"];
  const RangePersonTruth& p = frame_->people.at(0);
  EXPECT_EQ(p.pose, "standing");
  EXPECT_EQ(p.carrying, "none");
  EXPECT_EQ(p.visible_fraction, view["visible_fraction"].get<double>());
  EXPECT_EQ(view["box_xywh_px"][1].get<int>() + view["box_xywh_px"][3].get<int>(), 144);
  EXPECT_TRUE(p.truncated);
}

// --calibration: another file's believed section replaces the frame's own.
TEST_F(RangeDataTest, ACalibrationFileReplacesTheFramesBelievedOne) {
  core::RigCalibration truth = ReadCalibrationFile((dir_ / "calibration.yaml").string(), "true");
  core::RigCalibration refined = truth;
  refined.sensors[1].X_RS.translation() += core::Vec3(0.01, -0.02, 0.03);
  const fs::path file = dir_.parent_path() / "refined.yaml";
  WriteCalibrationFile(file.string(), truth, refined);
  const RangeFrameData f = LoadRangeFrame(dir_.string(), "tof", "thermal", file.string());
  ASSERT_TRUE(f.thermal.has_value());
  EXPECT_TRUE(f.thermal->X_RS.isApprox(refined.sensors[1].X_RS, 1e-12));
  EXPECT_FALSE(f.thermal->X_RS.isApprox(frame_->thermal->X_RS, 1e-6));
}

// The thermal image at the person, through the believed ToF -> thermal registration: skin
// 34.0 C at air >= 30 C, overalls skin + 0.55 (air - skin) = 31.8 C, boots 30.6 C
// (docs/thermal.md "Surface temperature", assets/materials.yaml): 303.7-307.2 K true, a little
// less apparent through emissivities 0.90-0.98 reflecting the 20 C surroundings.
TEST_F(RangeDataTest, ThermalTemperaturesAtThePersonAreBodyTemperatures) {
  const RangeFrameData& f = *frame_;
  const core::Transform X_TC = f.thermal->X_RS.inverse() * f.tof.X_RS;
  const core::Image<int> person = PersonOfPixel(f);
  std::vector<double> temperature_K;
  for (int y = 0; y < person.height(); ++y) {
    for (int x = 0; x < person.width(); ++x) {
      if (person.at(x, y) != 0 || std::isnan(f.points_C.at(x, y, 2))) continue;
      const core::Vec3 p_C(f.points_C.at(x, y, 0), f.points_C.at(x, y, 1), f.points_C.at(x, y, 2));
      core::Vec2 uv;
      if (!f.thermal->intrinsics.Project(X_TC * p_C, &uv)) continue;
      const int u = static_cast<int>(std::lround(uv.x())),
                v = static_cast<int>(std::lround(uv.y()));
      const core::ImageF& t = f.thermal_frame.temperature_K;
      if (u < 0 || v < 0 || u >= t.width() || v >= t.height() || std::isnan(t.at(u, v))) continue;
      temperature_K.push_back(t.at(u, v));
    }
  }
  ASSERT_GT(temperature_K.size(), 100u);
  const double median_K = Median(temperature_K);
  std::printf("thermal at the person: %zu samples, median %.2f K\n", temperature_K.size(),
              median_K);
  EXPECT_GT(median_K, 302.0);
  EXPECT_LT(median_K, 308.0);
}

TEST(RangeData, ErrorsNameTheFile) {
  const fs::path dir = RenderFrame("range_data_errors");
  // An instance image of another size than the depth image.
  const fs::path instance = dir / "gt" / "tof_instance.png";
  cv::imwrite(instance.string(), cv::Mat(10, 12, CV_16U, cv::Scalar(0)));
  try {
    LoadRangeFrame(dir.string());
    ADD_FAILURE() << "no error for a 12x10 instance image";
  } catch (const core::Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(instance.string() + ": 12x10 pixels, but ", 0), 0u)
        << e.what();
  }
  // A missing instance image; a sensor the calibration does not have.
  fs::remove(instance);
  try {
    LoadRangeFrame(dir.string());
    ADD_FAILURE() << "no error for a missing instance image";
  } catch (const core::Error& e) {
    EXPECT_EQ(std::string(e.what()), instance.string() + ": file missing");
  }
  fs::copy_file(dir / "tof_depth_mm.png", dir / "tof2_depth_mm.png");
  try {
    LoadRangeFrame(dir.string(), "tof2");
    ADD_FAILURE() << "no error for an unknown sensor";
  } catch (const core::Error& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir / "calibration.yaml").string() + ": believed.tof2: missing");
  }
  try {
    ListRangeFrames(dir.string(), "kinect");
    ADD_FAILURE() << "no error for a dataset without frames of that sensor";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find(dir.string() + ": no range frames"), std::string::npos);
  }
}

}  // namespace
}  // namespace tofir::eval
