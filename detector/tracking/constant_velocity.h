// Constant-velocity Kalman filter of a person in the ground plane (Bar-Shalom, Li &
// Kirubarajan, "Estimation with Applications to Tracking and Navigation", Wiley 2001: sec. 5.2
// for the filter, sec. 6.2.2 for the continuous white noise acceleration model).
//
// State x = [px py vx vy] in m and m/s, in a fixed (odometry) frame; covariance P in m², m²/s,
// m²/s². Transition over dt: F = [[I, dt I], [0, I]]. Process noise: white acceleration of power
// spectral density q (m²/s³) on each axis, integrated exactly over dt,
//   Q = q [[dt³/3 I, dt²/2 I], [dt²/2 I, dt I]],
// so predicting over dt1 then dt2 equals predicting over dt1 + dt2 (the frame rate may vary).
// Measurement: the position, z = H x + v with H = [I 0], v ~ N(0, R), R in m².
#pragma once

#include <Eigen/Core>

namespace tofir::detector {

Eigen::Matrix4d CvTransition(double dt_s);
Eigen::Matrix4d CvProcessNoise(double dt_s, double accel_psd_m2ps3);

// x <- F x, P <- F P F' + Q. dt_s >= 0.
void CvPredict(double dt_s, double accel_psd_m2ps3, Eigen::Vector4d* x, Eigen::Matrix4d* P);

// The innovation of a position measurement z with covariance R against the predicted (x, P).
struct Innovation {
  Eigen::Vector2d residual_m = Eigen::Vector2d::Zero();         // z - H x
  Eigen::Matrix2d covariance_m2 = Eigen::Matrix2d::Identity();  // S = H P H' + R
  double mahalanobis2 = 0;                                      // residual' S^-1 residual
  double log_det = 0;                                           // ln det S (S in m²)
};
Innovation CvInnovation(const Eigen::Vector4d& x, const Eigen::Matrix4d& P,
                        const Eigen::Vector2d& z_m, const Eigen::Matrix2d& R_m2);

// The Kalman update with gain K = P H' S^-1: x <- x + K residual, and the Joseph form
// P <- (I - K H) P (I - K H)' + K R K', which stays symmetric positive definite when R is tiny
// against P (a near-exact position measurement).
void CvCorrect(const Innovation& innovation, const Eigen::Matrix2d& R_m2, Eigen::Vector4d* x,
               Eigen::Matrix4d* P);

}  // namespace tofir::detector
