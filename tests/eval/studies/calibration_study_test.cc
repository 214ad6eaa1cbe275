#include "eval/studies/calibration_study.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/paths.h"
#include "core/scenario.h"
#include "scenes/generators/calibration_target.h"
#include "scenes/world/ray_scene.h"
#include "tests/test_util.h"

namespace tofir::eval {
namespace {

std::string CalibrationScenarioPath() {
  return std::string(TOFIR_SOURCE_DIR) + "/assets/scenarios/calibration.yaml";
}

// The board's inner corners lie on the shared edges of an ink and a paper tile: a ray just
// beside a corner along each diagonal hits ink on one diagonal and paper on the other.
TEST(CalibrationTarget, CornersSitBetweenInkAndPaper) {
  scenes::CalibrationTargetSpec spec;
  scenes::World world;
  world.materials = scenes::MaterialLibrary::Default();
  const int actor = scenes::AddCalibrationTarget(spec, &world);
  ASSERT_EQ(actor, 0);
  const scenes::Actor& target = world.actors[actor];
  ASSERT_EQ(target.parts.size(), 2u);
  // 8 x 6 squares, half of them ink; each square and border strip is 2 triangles.
  EXPECT_EQ(target.parts[1].mesh.TriangleCount(), 2u * 24);
  EXPECT_EQ(target.parts[0].mesh.TriangleCount(), 2u * (24 + 4));
  EXPECT_EQ(world.materials[target.parts[1].material].semantic_class,
            scenes::SemanticClass::kCalibrationTarget);

  scenes::WorldPose pose;
  const core::Transform X_WT = core::MakeTransform(core::Vec3(1, 2, 3), core::Vec3(10, 20, 30));
  scenes::PoseCalibrationTarget(actor, X_WT, &pose);
  scenes::RayScene scene(world);
  scene.SetPose(pose);
  const std::vector<core::Vec3> corners = scenes::CalibrationTargetCorners(spec);
  ASSERT_EQ(corners.size(), 35u);
  const double e = 0.002;  // 2 mm beside the corner, well inside the 4 cm squares
  for (const core::Vec3& c : corners) {
    int materials[4];
    const core::Vec2 offsets[4] = {{e, e}, {-e, -e}, {e, -e}, {-e, e}};
    for (int k = 0; k < 4; ++k) {
      scenes::Ray ray;
      const core::Vec3 p_T = c + core::Vec3(offsets[k].x(), offsets[k].y(), 0);
      ray.origin_W = (X_WT * (p_T + core::Vec3(0, 0, 1))).cast<float>();
      ray.direction_W = (-X_WT.linear().col(2)).cast<float>();
      const scenes::RayHit hit = scene.Intersect(ray);
      ASSERT_TRUE(hit.Hit());
      EXPECT_NEAR(hit.distance_m, 1.0, 1e-4);
      materials[k] = hit.material;
    }
    EXPECT_EQ(materials[0], materials[1]);
    EXPECT_EQ(materials[2], materials[3]);
    EXPECT_NE(materials[0], materials[2]);
  }
  // Top-left square (row 0 at +y, column 0 at -x) is ink.
  scenes::Ray ray;
  const core::Vec3 top_left = corners[0] + core::Vec3(-0.02, 0.02, 1);
  ray.origin_W = (X_WT * top_left).cast<float>();
  ray.direction_W = (-X_WT.linear().col(2)).cast<float>();
  EXPECT_EQ(scene.Intersect(ray).material, world.materials.Id("calibration_ink"));
}

TEST(CalibrationTarget, ValidateRejectsBadSpecs) {
  scenes::CalibrationTargetSpec spec;
  spec.inner_rows = 1;
  EXPECT_THROW(spec.Validate(), core::Error);
  spec = {};
  spec.square_m = 0;
  EXPECT_THROW(spec.Validate(), core::Error);
  spec = {};
  spec.ink_emissivity = 1.5;
  EXPECT_THROW(spec.Validate(), core::Error);
}

TEST(CalibrationStudy, RejectsBadInput) {
  const core::Scenario scenario = core::LoadScenarioFile(CalibrationScenarioPath());
  const std::string dir = testing::TempDir("calibration_study_bad").string();
  EXPECT_THROW(RunCalibrationStudy(scenario, 2, dir, 2), core::Error);
  core::Scenario tof_only = scenario;
  tof_only.rig.sensors.resize(1);
  EXPECT_THROW(RunCalibrationStudy(tof_only, 10, dir, 2), core::Error);
  // A board that can never fit the thermal camera's 25 deg field of view at <= 2.5 m.
  CalibrationStudyOptions huge;
  huge.target.square_m = 0.5;
  EXPECT_THROW(RunCalibrationStudy(scenario, 5, dir, 2, huge), core::Error);
}

// Ten poses of the default 6 x 4 board: OpenCV recovers both cameras and the ToF-to-thermal
// extrinsics.
TEST(CalibrationStudy, RecoversTheRig) {
  const core::Scenario scenario = core::LoadScenarioFile(CalibrationScenarioPath());
  const std::filesystem::path dir = testing::TempDir("calibration_study");
  const int poses = 10;
  const CalibrationStudyResult r = RunCalibrationStudy(scenario, poses, dir.string(), 0);

  // The truth the scenario sets: thermal 6 cm to the right, 1 cm ahead and 2 cm above the ToF.
  EXPECT_NEAR(r.X_thermal_tof_true.translation().norm(), std::sqrt(0.01 + 0.36 + 0.04) * 0.1, 1e-3);
  std::printf("tof views %d fx %.3f%% fy %.3f%% cx %.3f cy %.3f rms %.3f corner %.3f\n",
              r.tof.views, r.tof.fx_error_percent, r.tof.fy_error_percent, r.tof.cx_error_px,
              r.tof.cy_error_px, r.tof.reprojection_rms_px, r.tof.corner_error_rms_px);
  std::printf("thermal views %d fx %.3f%% fy %.3f%% cx %.3f cy %.3f rms %.3f corner %.3f\n",
              r.thermal.views, r.thermal.fx_error_percent, r.thermal.fy_error_percent,
              r.thermal.cx_error_px, r.thermal.cy_error_px, r.thermal.reprojection_rms_px,
              r.thermal.corner_error_rms_px);
  std::printf("stereo %d views: t %.2f mm, R %.3f deg, rms %.3f\n", r.stereo_views,
              r.translation_error_mm, r.rotation_error_deg, r.stereo_rms_px);

  // Corners are found in most poses (all 10 here; a single miss is tolerated).
  EXPECT_GE(r.tof.views, 9);
  EXPECT_GE(r.thermal.views, 9);
  EXPECT_GE(r.stereo_views, 8);
  // Focal lengths. The detected corners lie within ~0.05 px of the truth (corner_error_rms_px),
  // but the board spans only ~60 x 45 SR4000 pixels at 1.1-1.8 m, so the ToF focal length is
  // fixed only by the perspective of <= 40 deg tilts: 2.8 % at 10 poses, 1.7 % at 20; 4 %
  // allows for that. The A300 sees the board over ~200 px: 0.1 %, bound 0.5 %.
  EXPECT_LT(r.tof.corner_error_rms_px, 0.1);
  EXPECT_LT(r.thermal.corner_error_rms_px, 0.1);
  EXPECT_LT(std::abs(r.tof.fx_error_percent), 4.0);
  EXPECT_LT(std::abs(r.tof.fy_error_percent), 4.0);
  EXPECT_LT(std::abs(r.thermal.fx_error_percent), 0.5);
  EXPECT_LT(std::abs(r.thermal.fy_error_percent), 0.5);
  // Extrinsics. Across the line of sight, 0.05 px of the ToF (1 px = 6.8 mm at 1.5 m) is
  // 0.3 mm per corner, and 240 corners average it further: 3 mm is a generous bound. Along
  // the line of sight the ToF focal-length error becomes a range error of (df / f) z, up to
  // 4 % of 1.8 m = 72 mm; the measured error must be that and nothing else (+ 5 mm).
  const core::Vec3 dt =
      r.X_thermal_tof_estimated.translation() - r.X_thermal_tof_true.translation();
  EXPECT_LT(std::hypot(dt.x(), dt.y()), 0.003);
  EXPECT_LT(std::abs(dt.z()), std::abs(r.tof.fx_error_percent) / 100 * 1.8 + 0.005);
  EXPECT_LT(r.translation_error_mm, 75.0);
  // Rotation: 0.05 px over a ~60 px board is ~0.05 deg per view; bound 0.5 deg.
  EXPECT_LT(r.rotation_error_deg, 0.5);

  // The report and the images of every pose.
  std::ifstream in(dir / "report.json");
  ASSERT_TRUE(in.good());
  const nlohmann::json report = nlohmann::json::parse(in);
  EXPECT_EQ(report.at("poses").get<int>(), poses);
  EXPECT_NEAR(report.at("extrinsics").at("translation_error_mm").get<double>(),
              r.translation_error_mm, 1e-9);
  EXPECT_EQ(report.at("pose_list").size(), static_cast<std::size_t>(poses));
  for (int i = 0; i < poses; ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "pose_%03d", i);
    EXPECT_TRUE(std::filesystem::exists(dir / "poses" / (std::string(name) + "_tof.png")));
    EXPECT_TRUE(std::filesystem::exists(dir / "poses" / (std::string(name) + "_thermal.png")));
  }
}

}  // namespace
}  // namespace tofir::eval
