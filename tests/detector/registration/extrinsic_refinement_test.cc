// RefineExtrinsics on the analytic board scene (synthetic_boards.h): from believed extrinsics off
// by 2 cm and 1 degree, in several directions, it recovers the thermal camera's pose.
#include "detector/registration/extrinsic_refinement.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/detector/registration/synthetic_boards.h"

namespace tofir::detector {
namespace {

// The thermal camera 7 cm right of the ToF camera, as on the default rig.
core::Transform TrueThermalInToF() {
  core::Transform X_CT = core::Transform::Identity();
  X_CT.translation() = core::Vec3(0.07, 0, 0);
  return X_CT;
}

struct InjectedError {
  core::Vec3 translation_m;
  core::Vec3 rotation_axis;  // 1 degree about it
};

class RecoversInjectedError : public ::testing::TestWithParam<InjectedError> {};

// Across the optical axis the position comes back within 2 mm; along it (a change of scale, the
// least constrained direction: 5 mm at 3 m is 0.25 px at the image's edge) within 6 mm; the
// rotation within 0.1 degree (1.3 thermal pixels). Measured: 0.2-0.8 mm across, 4.2-4.8 mm
// along, 0.043-0.049 degree.
TEST_P(RecoversInjectedError, WithinMillimetresAndATenthOfADegree) {
  const core::Transform X_CT = TrueThermalInToF();
  const std::vector<RegistrationFrame> frames = SyntheticFrames(8, X_CT);

  core::Transform error = core::Transform::Identity();
  error.linear() =
      Eigen::AngleAxisd(core::DegToRad(1.0), GetParam().rotation_axis.normalized()).matrix();
  error.translation() = GetParam().translation_m;
  const core::Transform X_CT_believed = X_CT * error;

  ExtrinsicRefinementOptions options;
  options.parameters = RefinedParameters::kAll;  // the boards constrain all six
  options.threads = 2;
  const ExtrinsicRefinement r =
      RefineExtrinsics(frames, ThermalIntrinsics(), X_CT_believed.inverse(), options);
  ASSERT_TRUE(r.improved);
  // The refined thermal camera in the true one's frame.
  const core::Transform residual = X_CT.inverse() * r.X_TC.inverse();
  const core::Vec3 t = residual.translation();
  EXPECT_LT(std::hypot(t.x(), t.y()), 0.002) << t.transpose();
  EXPECT_LT(std::abs(t.z()), 0.006) << t.transpose();
  EXPECT_LT(core::RadToDeg(Eigen::AngleAxisd(residual.linear()).angle()), 0.1);
  EXPECT_GT(r.score_after, r.score_before);
}

INSTANTIATE_TEST_SUITE_P(Directions, RecoversInjectedError,
                         ::testing::Values(InjectedError{{0.02, 0, 0}, {0, 1, 0}},
                                           InjectedError{{0, 0.02, 0}, {1, 0, 0}},
                                           InjectedError{{0, 0, 0.02}, {0, 0, 1}},
                                           InjectedError{{0.0115, -0.0115, 0.0115}, {1, 1, -1}}));

TEST(RefineExtrinsics, ScoreDoesNotDependOnTheThreadCount) {
  const std::vector<RegistrationFrame> frames = SyntheticFrames(3, TrueThermalInToF());
  const core::Transform X_TC = TrueThermalInToF().inverse();
  const EdgeAlignment one(frames, ThermalIntrinsics(), 4, 1);
  const EdgeAlignment three(frames, ThermalIntrinsics(), 4, 3);
  EXPECT_EQ(one.Score(X_TC), three.Score(X_TC));
}

}  // namespace
}  // namespace tofir::detector
