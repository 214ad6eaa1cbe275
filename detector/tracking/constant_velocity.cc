#include "detector/tracking/constant_velocity.h"

#include <cmath>

#include <Eigen/Cholesky>

#include "core/error.h"

namespace tofir::detector {

Eigen::Matrix4d CvTransition(double dt_s) {
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F.topRightCorner<2, 2>() = dt_s * Eigen::Matrix2d::Identity();
  return F;
}

Eigen::Matrix4d CvProcessNoise(double dt_s, double accel_psd_m2ps3) {
  // Bar-Shalom sec. 6.2.2: Q = q [[dt³/3, dt²/2], [dt²/2, dt]] per axis.
  const Eigen::Matrix2d I = Eigen::Matrix2d::Identity();
  Eigen::Matrix4d Q;
  Q << dt_s * dt_s * dt_s / 3 * I, dt_s * dt_s / 2 * I, dt_s * dt_s / 2 * I, dt_s * I;
  return accel_psd_m2ps3 * Q;
}

void CvPredict(double dt_s, double accel_psd_m2ps3, Eigen::Vector4d* x, Eigen::Matrix4d* P) {
  TOFIR_CHECK(dt_s >= 0);
  const Eigen::Matrix4d F = CvTransition(dt_s);
  *x = F * *x;
  *P = F * *P * F.transpose() + CvProcessNoise(dt_s, accel_psd_m2ps3);
}

Innovation CvInnovation(const Eigen::Vector4d& x, const Eigen::Matrix4d& P,
                        const Eigen::Vector2d& z_m, const Eigen::Matrix2d& R_m2) {
  Innovation in;
  in.residual_m = z_m - x.head<2>();
  in.covariance_m2 = P.topLeftCorner<2, 2>() + R_m2;
  const Eigen::LLT<Eigen::Matrix2d> llt(in.covariance_m2);
  TOFIR_CHECK(llt.info() == Eigen::Success);
  // d² = |L^-1 r|², ln det S = 2 sum ln L_ii for S = L L'.
  in.mahalanobis2 = llt.matrixL().solve(in.residual_m).squaredNorm();
  const Eigen::Matrix2d L = llt.matrixL();
  in.log_det = 2 * (std::log(L(0, 0)) + std::log(L(1, 1)));
  return in;
}

void CvCorrect(const Innovation& innovation, const Eigen::Matrix2d& R_m2, Eigen::Vector4d* x,
               Eigen::Matrix4d* P) {
  // K = P H' S^-1, with P H' the first two columns of P (S symmetric).
  const Eigen::Matrix<double, 4, 2> PHt = P->leftCols<2>();
  const Eigen::Matrix<double, 4, 2> K =
      innovation.covariance_m2.llt().solve(PHt.transpose()).transpose();
  *x += K * innovation.residual_m;
  Eigen::Matrix4d I_KH = Eigen::Matrix4d::Identity();
  I_KH.leftCols<2>() -= K;
  *P = I_KH * *P * I_KH.transpose() + K * R_m2 * K.transpose();
}

}  // namespace tofir::detector
