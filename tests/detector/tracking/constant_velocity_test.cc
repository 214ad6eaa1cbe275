#include "detector/tracking/constant_velocity.h"

#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/LU>

namespace tofir::detector {
namespace {

TEST(ConstantVelocity, ProcessNoiseIsBarShalomsCwnaMatrix) {
  // dt = 0.2 s, q = 1.5 m²/s³: q dt³/3 = 0.004 m², q dt²/2 = 0.03 m²/s, q dt = 0.3 m²/s²; the
  // two axes are independent.
  const Eigen::Matrix4d Q = CvProcessNoise(0.2, 1.5);
  Eigen::Matrix4d expected;
  expected << 0.004, 0, 0.03, 0,  //
      0, 0.004, 0, 0.03,          //
      0.03, 0, 0.3, 0,            //
      0, 0.03, 0, 0.3;
  EXPECT_TRUE(Q.isApprox(expected, 1e-14)) << Q;
}

TEST(ConstantVelocity, PredictionComposesOverTime) {
  // Continuous white noise integrated exactly: 0.2 s then 0.3 s equals 0.5 s at once,
  // F(b) (F(a) P F(a)' + Q(a)) F(b)' + Q(b) = F(a + b) P F(a + b)' + Q(a + b).
  Eigen::Vector4d x(1, -2, 0.5, 1.25);
  Eigen::Matrix4d P;
  P << 0.3, 0.01, 0.05, 0, 0.01, 0.2, 0, 0.02, 0.05, 0, 0.6, 0.1, 0, 0.02, 0.1, 0.4;
  Eigen::Vector4d x_steps = x, x_once = x;
  Eigen::Matrix4d P_steps = P, P_once = P;
  CvPredict(0.2, 0.8, &x_steps, &P_steps);
  CvPredict(0.3, 0.8, &x_steps, &P_steps);
  CvPredict(0.5, 0.8, &x_once, &P_once);
  EXPECT_TRUE(x_steps.isApprox(x_once, 1e-15));
  EXPECT_TRUE(P_steps.isApprox(P_once, 1e-14)) << P_steps - P_once;
  // The mean follows the constant-velocity prediction: p + 0.5 v.
  EXPECT_TRUE(x_once.isApprox(Eigen::Vector4d(1.25, -1.375, 0.5, 1.25), 1e-15));
}

TEST(ConstantVelocity, InnovationByHand) {
  // S = diag(0.3 + 0.1, 0.2 + 0.3) = diag(0.4, 0.5); r = (0.4, 0.5);
  // d² = 0.16 / 0.4 + 0.25 / 0.5 = 0.9; ln det S = ln 0.2.
  const Eigen::Vector4d x(1, 2, 0, 0);
  const Eigen::Matrix4d P = Eigen::Vector4d(0.3, 0.2, 1, 1).asDiagonal();
  const Eigen::Matrix2d R = Eigen::Vector2d(0.1, 0.3).asDiagonal();
  const Innovation in = CvInnovation(x, P, Eigen::Vector2d(1.4, 2.5), R);
  EXPECT_TRUE(in.residual_m.isApprox(Eigen::Vector2d(0.4, 0.5), 1e-15));
  EXPECT_NEAR(in.mahalanobis2, 0.9, 1e-14);
  EXPECT_NEAR(in.log_det, std::log(0.2), 1e-14);
}

TEST(ConstantVelocity, CorrectionByHand) {
  // Per axis P = [[p, c], [c, w]] = [[0.3, 0.1], [0.1, 0.5]], r = 0.1, residual 0.4:
  // K = (p, c) / (p + r) = (0.75, 0.25), so x += 0.3, v += 0.1;
  // P+ = P - K (p + r) K': p+ = 0.3 - 0.09 / 0.4 = 0.075, c+ = 0.1 - 0.03 / 0.4 = 0.025,
  // w+ = 0.5 - 0.01 / 0.4 = 0.475.
  Eigen::Vector4d x(1, 2, -1, 0.5);
  Eigen::Matrix4d P;
  P << 0.3, 0, 0.1, 0, 0, 0.3, 0, 0.1, 0.1, 0, 0.5, 0, 0, 0.1, 0, 0.5;
  const Eigen::Matrix2d R = 0.1 * Eigen::Matrix2d::Identity();
  const Innovation in = CvInnovation(x, P, Eigen::Vector2d(1.4, 2.4), R);
  CvCorrect(in, R, &x, &P);
  EXPECT_TRUE(x.isApprox(Eigen::Vector4d(1.3, 2.3, -0.9, 0.6), 1e-14)) << x;
  Eigen::Matrix4d expected;
  expected << 0.075, 0, 0.025, 0, 0, 0.075, 0, 0.025, 0.025, 0, 0.475, 0, 0, 0.025, 0, 0.475;
  EXPECT_TRUE(P.isApprox(expected, 1e-13)) << P;
}

TEST(ConstantVelocity, JosephFormEqualsStandardFormWithCorrelatedNoise) {
  // The Joseph form equals P - K S K' for the optimal gain K = P H' S^-1, here computed with an
  // explicit inverse.
  Eigen::Vector4d x(0, 0, 1, 0);
  Eigen::Matrix4d P;
  P << 0.5, 0.1, 0.2, 0.05, 0.1, 0.4, 0.03, 0.15, 0.2, 0.03, 0.9, 0.1, 0.05, 0.15, 0.1, 0.7;
  Eigen::Matrix2d R;
  R << 0.04, 0.01, 0.01, 0.09;
  const Eigen::Matrix<double, 2, 4> H = Eigen::Matrix<double, 2, 4>::Identity();
  const Eigen::Matrix2d S = H * P * H.transpose() + R;
  const Eigen::Matrix<double, 4, 2> K = P * H.transpose() * S.inverse();
  const Eigen::Vector2d z(0.3, -0.2);
  const Eigen::Vector4d x_expected = x + K * (z - H * x);
  const Eigen::Matrix4d P_expected = P - K * S * K.transpose();
  CvCorrect(CvInnovation(x, P, z, R), R, &x, &P);
  EXPECT_TRUE(x.isApprox(x_expected, 1e-13));
  EXPECT_TRUE(P.isApprox(P_expected, 1e-13)) << P - P_expected;
}

}  // namespace
}  // namespace tofir::detector
