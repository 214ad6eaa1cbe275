// The rig calibration study (docs/calibration.md): renders the
// simulated checkerboard (scenes/generators/calibration_target.h) in N poses with a scenario's ToF
// and thermal cameras, detects its corners with OpenCV (findChessboardCorners + cornerSubPix),
// calibrates each camera (calibrateCamera) and the ToF-to-thermal extrinsics (stereoCalibrate
// with the intrinsics fixed), and compares what OpenCV recovered with the true rig.
//
//   option                 units  default  meaning
//   target                 -      6 x 4    the board: 6 x 4 inner corners, 5 cm squares, 3.5 cm
//                                          border (scenes/generators/calibration_target.h)
//   min_distance_m         m      0.8      board centre distance from the thermal camera
//   max_distance_m         m      2.5
//   max_tilt_deg           deg    40       tilt about each of the board's in-plane axes
//   max_roll_deg           deg    15       rotation about the board normal (keeps row 0 at the
//                                          top of the image, which orients the symmetric board)
//   min_square_px          px     6        smallest corner spacing a pose may show either camera
//   heat_blur_sigma_m      m      0.002    heat diffusion in the paper, see below
//   estimate_distortion    -      false    also estimate k1 k2 (else fixed at the preset's values)
//   write_images           -      true     8-bit PNGs of every pose in <out>/poses/
//
// Poses: pose i is drawn from core::Rng keyed by (scenario seed, i, try): distance uniform in
// [min, max], centre within the central 70 % of the thermal field of view (the narrower one),
// facing the thermal camera, then tilted and rolled uniformly; a draw is kept when the whole
// board (border included) projects at least 3 px inside both images, faces both cameras
// within 65 degrees and shows neighbouring corners at least min_square_px apart in both. With
// the SR4000 (220 px focal length) and the A300 (25 deg field of view) these constraints, not
// the distance range, bound the poses: the board fits the A300 from about 1.1 m and its squares
// shrink below 6 ToF pixels beyond about 1.8 m. Same scenario, same poses, images and figures.
//
// Heat diffusion (an image-space approximation): the thermal apparent-temperature image is
// blurred with a Gaussian of heat_blur_sigma_m projected to pixels at the board centre,
// sigma_px = sigma_m * fx / z (tilt ignored), on top of the camera's own PSF. It is applied
// after the camera's noise, so it also lowers the 50 mK NETD noise by about 1 / (2 sqrt(pi)
// sigma_px); against the 10 K ink-paper contrast that noise is negligible either way.
//
// 8-bit images: ToF amplitude maps its [1 %, 99.5 %] percentiles onto [0, 255]; thermal maps
// [0.5 %, 99.5 %] inverted (warm ink dark), so both show dark ink on light paper as OpenCV's
// detector expects. Both are upsampled (bicubic) to at least 640 px wide for detection, the
// corners refined there and mapped back to native pixels (OpenCV centre convention).
// Calibration estimates fx, fy, cx, cy; p1 = p2 = k3 = 0 are fixed, and k1, k2 are fixed at the
// preset's nominal distortion unless estimate_distortion: the A300's narrow field of view keeps
// the board inside the central ~55 % of the ToF image, where k1 and k2 trade against the focal
// length and principal point (with them free, 10 poses left the SR4000's fy 5 % and cy 21 px
// off).
#pragma once

#include <string>
#include <vector>

#include "core/camera_model.h"
#include "core/math.h"
#include "core/scenario.h"
#include "scenes/generators/calibration_target.h"
#include "sensor_models/render_quality.h"

namespace tofir::eval {

struct CalibrationStudyOptions {
  CalibrationStudyOptions() {
    target.inner_rows = 4;
    target.inner_cols = 6;
    target.square_m = 0.05;
    target.border_m = 0.035;
  }
  scenes::CalibrationTargetSpec target;
  double min_distance_m = 0.8;
  double max_distance_m = 2.5;
  double max_tilt_deg = 40;
  double max_roll_deg = 15;
  double min_square_px = 6;
  double heat_blur_sigma_m = 0.002;
  bool estimate_distortion = false;
  bool write_images = true;
  // How hard the two cameras sample their pixels (sensor_models/render_quality.h).
  sensors::RenderQuality quality = sensors::RenderQuality::kStandard;

  // core::Error naming the option when out of range (distances in (0, 50] with min < max, tilt
  // in [0, 60], roll in [0, 30], min_square_px in [2, 100], blur in [0, 0.05] m) or the target is
  // invalid.
  void Validate() const;
};

// One camera's recovered intrinsics against the truth.
struct CameraCalibrationResult {
  std::string sensor;  // scenario sensor name
  std::string model;   // preset
  core::CameraIntrinsics truth;
  core::CameraIntrinsics estimated;  // fx fy cx cy and distortion as calibrated
  int views = 0;                     // poses where the board was found
  double reprojection_rms_px = 0;    // calibrateCamera's RMS
  double fx_error_percent = 0;       // 100 (est - true) / true
  double fy_error_percent = 0;
  double cx_error_px = 0;  // est - true
  double cy_error_px = 0;
  double corner_error_rms_px = 0;  // detected corners against the true projections, all views
};

// What happened to one pose.
struct CalibrationPose {
  core::Transform X_WT = core::Transform::Identity();  // target in the world
  double distance_m = 0;                               // board centre from the thermal camera
  double tilt_deg = 0;  // angle between the board normal and the line of sight to the thermal
  bool found_tof = false;
  bool found_thermal = false;
  int tof_saturated_pixels = 0;  // pixels where a ToF bucket reached the full well
  // Detected corners against the true projections, px (0 where not found).
  double tof_corner_error_rms_px = 0;
  double thermal_corner_error_rms_px = 0;
};

struct CalibrationStudyResult {
  int poses = 0;
  int stereo_views = 0;  // poses found by both cameras (used by stereoCalibrate)
  std::vector<CalibrationPose> pose_list;
  CameraCalibrationResult tof;
  CameraCalibrationResult thermal;
  // ToF camera frame in the thermal camera frame: p_thermal = X_thermal_tof * p_tof (OpenCV's
  // stereoCalibrate R, T with camera 1 = ToF).
  core::Transform X_thermal_tof_true = core::Transform::Identity();
  core::Transform X_thermal_tof_estimated = core::Transform::Identity();
  double translation_error_mm = 0;  // |T_est - T_true|
  double rotation_error_deg = 0;    // angle of R_est R_true^T
  double stereo_rms_px = 0;         // stereoCalibrate's RMS
};

// Runs the study on the scenario's first `tof` and first `thermal` sensor and writes
// <out_dir>/report.json (and <out_dir>/poses/pose_<i>_{tof,thermal}.png). `poses` in [3, 1000];
// `threads` <= 0 uses all cores. core::Error when the rig lacks either sensor type, `poses` is
// out of range, no pose fits both fields of view, fewer than 3 poses are detected by a camera,
// or the folder cannot be written.
CalibrationStudyResult RunCalibrationStudy(const core::Scenario& scenario, int poses,
                                           const std::string& out_dir, int threads);
CalibrationStudyResult RunCalibrationStudy(const core::Scenario& scenario, int poses,
                                           const std::string& out_dir, int threads,
                                           const CalibrationStudyOptions& options);

}  // namespace tofir::eval
