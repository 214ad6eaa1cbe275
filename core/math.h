// Frames and transforms (DESIGN.md "Coordinates"): world x forward along the drift, y left,
// z up, metres; camera frames follow OpenCV (x right, y down, z forward). A transform X_AB maps
// points from frame B into frame A: p_A = X_AB * p_B.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tofir::core {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec3f = Eigen::Vector3f;
using Mat3 = Eigen::Matrix3d;
using Transform = Eigen::Isometry3d;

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

}  // namespace tofir::core
