// Frames and transforms (docs/architecture.md): world x forward along the drift, y left,
// z up, metres; camera frames follow OpenCV (x right, y down, z forward). A transform X_AB maps
// points from frame B into frame A: p_A = X_AB * p_B.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace tofir::core {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec3f = Eigen::Vector3f;
using Mat3 = Eigen::Matrix3d;
using Transform = Eigen::Isometry3d;

// Standard gravity, m/s².
constexpr double kGravity_mps2 = 9.81;

constexpr double kPi = 3.14159265358979323846;
constexpr double kSpeedOfLight_mps = 299792458.0;

inline double DegToRad(double deg) { return deg * kPi / 180.0; }
inline double RadToDeg(double rad) { return rad * 180.0 / kPi; }
inline double CelsiusToKelvin(double c) { return c + 273.15; }
inline double KelvinToCelsius(double k) { return k - 273.15; }

// Rotation from roll, pitch, yaw in degrees about fixed x, y, z: R = Rz(yaw) Ry(pitch) Rx(roll).
Mat3 RotationFromRpyDeg(const Vec3& rpy_deg);
// The inverse: roll, pitch, yaw in degrees.
Vec3 RpyDegFromRotation(const Mat3& R);
Transform MakeTransform(const Vec3& translation, const Vec3& rpy_deg);

// The fixed rotation from a body frame that looks along +x (x forward, y left, z up) to the
// OpenCV camera frame: R_BC maps camera axes (x right, y down, z forward) into the body frame.
Mat3 R_BodyCamera();

// Moller-Trumbore: where the line o + t d meets the triangle (a, b, c), with the barycentric
// coordinates u of b and v of c. False when the line misses the triangle or is parallel to it
// (|det| < min_det, det = (b - a) . (d x (c - a))); t is not restricted to a ray's interval.
inline bool IntersectLineTriangle(const Vec3& o, const Vec3& d, const Vec3& a, const Vec3& b,
                                  const Vec3& c, double min_det, double* t, double* u, double* v) {
  const Vec3 e1 = b - a, e2 = c - a, p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < min_det) return false;
  const Vec3 s = o - a;
  *u = s.dot(p) / det;
  if (*u < 0 || *u > 1) return false;
  const Vec3 q = s.cross(e1);
  *v = d.dot(q) / det;
  if (*v < 0 || *u + *v > 1) return false;
  *t = e2.dot(q) / det;
  return true;
}

}  // namespace tofir::core
