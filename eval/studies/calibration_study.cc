#include "eval/studies/calibration_study.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/rng.h"
#include "io/atomic_file.h"
#include "io/png_io.h"
#include "scenes/world/ray_scene.h"
#include "scenes/world/world_builder.h"
#include "sensor_models/media/participating_medium.h"
#include "sensor_models/rig/rig.h"
#include "sensor_models/sensor.h"

namespace tofir::eval {
namespace {

constexpr uint64_t kPoseStreamTag = 0xCA1B;  // keys the pose draws apart from other streams
constexpr int kMaxTries = 5000;              // draws per pose before giving up
constexpr double kImageMargin_px = 3;

// Every renderer call sees the same world pose: the scenario's at t = 0 with the target placed.
class FixedPoseSource : public scenes::PoseSource {
 public:
  explicit FixedPoseSource(scenes::WorldPose pose) : pose_(std::move(pose)) {}
  scenes::WorldPose PoseAt(double time_s) const override {
    scenes::WorldPose p = pose_;
    p.time_s = time_s;
    return p;
  }

 private:
  scenes::WorldPose pose_;
};

// The value below which a fraction q of the finite values lie.
double Percentile(std::vector<float> v, double q) {
  v.erase(std::remove_if(v.begin(), v.end(), [](float x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return 0;
  const std::size_t k =
      std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// Linear map of [lo, hi] onto [0, 255] (inverted: hi -> 0), NaN -> 255 (treated as background).
cv::Mat ToU8(const core::ImageF& image, double lo, double hi, bool invert) {
  cv::Mat out(image.height(), image.width(), CV_8UC1);
  const double scale = hi > lo ? 255.0 / (hi - lo) : 0.0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const float v = image.at(x, y);
      double g = std::isfinite(v) ? (v - lo) * scale : (invert ? 0.0 : 255.0);
      if (invert) g = 255.0 - g;
      out.at<uint8_t>(y, x) = static_cast<uint8_t>(std::clamp(std::lround(g), 0L, 255L));
    }
  }
  return out;
}

core::ImageU8 FromMat(const cv::Mat& mat) {
  core::ImageU8 image(mat.cols, mat.rows);
  for (int y = 0; y < mat.rows; ++y) {
    for (int x = 0; x < mat.cols; ++x) image.at(x, y) = mat.at<uint8_t>(y, x);
  }
  return image;
}

// Chessboard corners of an 8-bit image in native pixels (OpenCV centre convention), ordered
// row-major with row 0 at the top; false when the board is not found.
bool DetectCorners(const cv::Mat& image, cv::Size pattern, std::vector<cv::Point2f>* corners) {
  // Upsample small sensor images: the detector's quads need several pixels per square.
  const int factor = std::max(1, static_cast<int>(std::ceil(640.0 / image.cols)));
  cv::Mat up;
  cv::resize(image, up, cv::Size(image.cols * factor, image.rows * factor), 0, 0, cv::INTER_CUBIC);
  // OpenCV's sector-based detector (findChessboardCornersSB, Duda and Frese 2018), which
  // refines its own corners: on these images its corners lie within 0.1 px of the truth where
  // the classic detector + cornerSubPix on the upsampled image is off by 0.2-0.5 px. The
  // classic detector is the fallback.
  std::vector<cv::Point2f> found;
  if (!cv::findChessboardCornersSB(up, pattern, found,
                                   cv::CALIB_CB_EXHAUSTIVE | cv::CALIB_CB_ACCURACY)) {
    if (!cv::findChessboardCorners(up, pattern, found,
                                   cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
      return false;
    }
    // Refinement window: about 0.4 of the smallest corner spacing (it must not reach the next
    // corner).
    double spacing = std::numeric_limits<double>::infinity();
    for (int r = 0; r < pattern.height; ++r) {
      for (int c = 0; c + 1 < pattern.width; ++c) {
        const cv::Point2f d = found[r * pattern.width + c + 1] - found[r * pattern.width + c];
        spacing = std::min(spacing, std::hypot(static_cast<double>(d.x), static_cast<double>(d.y)));
      }
    }
    const int win = std::clamp(static_cast<int>(0.4 * spacing), 2, 15);
    cv::cornerSubPix(up, found, cv::Size(win, win), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-3));
  }
  // The board is symmetric under a half turn; the poses keep row 0 at the top and column 0 at
  // the left (|roll| <= 30 deg), so a detection running right to left is reversed.
  if (found.back().x < found.front().x) std::reverse(found.begin(), found.end());
  // Upsampled pixel centre u' = (u + 0.5) f - 0.5.
  for (cv::Point2f& p : found) {
    p.x = static_cast<float>((p.x + 0.5) / factor - 0.5);
    p.y = static_cast<float>((p.y + 0.5) / factor - 0.5);
  }
  *corners = std::move(found);
  return true;
}

// Projects a world point into a sensor; false when behind it.
bool ProjectWorld(const core::CameraIntrinsics& k, const core::Transform& X_WS,
                  const core::Vec3& p_W, core::Vec2* pixel) {
  return k.Project(X_WS.inverse() * p_W, pixel);
}

// True when the whole board (border included) projects inside the image with a margin, faces
// the camera within max_view_angle_deg, and neighbouring inner corners are at least
// min_square_px apart (the detector needs a few pixels per square).
bool BoardInside(const scenes::CalibrationTargetSpec& spec, const core::Transform& X_WT,
                 const core::CameraIntrinsics& k, const core::Transform& X_WS,
                 double max_view_angle_deg, double min_square_px) {
  for (const core::Vec3& q_T : scenes::CalibrationTargetOutline(spec)) {
    core::Vec2 px;
    if (!ProjectWorld(k, X_WS, X_WT * q_T, &px)) return false;
    if (px.x() < kImageMargin_px || px.y() < kImageMargin_px ||
        px.x() > k.width - 1 - kImageMargin_px || px.y() > k.height - 1 - kImageMargin_px) {
      return false;
    }
  }
  // The board's front (+z of T) must face the camera.
  const core::Vec3 to_camera = (X_WS.translation() - X_WT.translation()).normalized();
  const core::Vec3 normal = X_WT.linear().col(2);
  if (normal.dot(to_camera) <= std::cos(max_view_angle_deg * M_PI / 180.0)) return false;
  const std::vector<core::Vec3> corners = scenes::CalibrationTargetCorners(spec);
  std::vector<core::Vec2> px(corners.size());
  for (std::size_t i = 0; i < corners.size(); ++i) {
    if (!ProjectWorld(k, X_WS, X_WT * corners[i], &px[i])) return false;
  }
  const int cols = spec.inner_cols;
  for (int r = 0; r < spec.inner_rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const core::Vec2& p = px[r * cols + c];
      if (c + 1 < cols && (px[r * cols + c + 1] - p).norm() < min_square_px) return false;
      if (r + 1 < spec.inner_rows && (px[(r + 1) * cols + c] - p).norm() < min_square_px) {
        return false;
      }
    }
  }
  return true;
}

double AngleDeg(const core::Mat3& R) { return Eigen::AngleAxisd(R).angle() * 180.0 / M_PI; }

core::Transform FromCv(const cv::Mat& R, const cv::Mat& T) {
  core::Transform X = core::Transform::Identity();
  core::Mat3 m;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m(i, j) = R.at<double>(i, j);
  }
  X.linear() = m;
  X.translation() = core::Vec3(T.at<double>(0), T.at<double>(1), T.at<double>(2));
  return X;
}

// One camera's detections and calibration.
struct CameraRun {
  int index = -1;  // in the rig
  core::CameraIntrinsics truth;
  std::vector<std::vector<cv::Point2f>> corners;  // per pose (empty where not found)
  cv::Mat K, D;
  double sum_sq_corner_error = 0;
  int corner_count = 0;
};

CameraCalibrationResult Calibrate(const std::string& name, const std::string& model,
                                  const std::vector<cv::Point3f>& board, bool estimate_distortion,
                                  CameraRun* run) {
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image;
  for (const auto& c : run->corners) {
    if (c.empty()) continue;
    object.push_back(board);
    image.push_back(c);
  }
  if (image.size() < 3) {
    throw core::Error("calibration study: the board was found in " + std::to_string(image.size()) +
                      " poses of sensor '" + name + "', at least 3 are needed; use more poses");
  }
  const core::CameraIntrinsics& t = run->truth;
  // Start from the nominal focal length at the image centre, as a user with a datasheet would.
  run->K = (cv::Mat_<double>(3, 3) << t.fx, 0, 0.5 * t.width - 0.5, 0, t.fy, 0.5 * t.height - 0.5,
            0, 0, 1);
  // Distortion starts from (and, unless estimated, stays at) the preset's nominal values.
  run->D = cv::Mat::zeros(5, 1, CV_64F);
  for (int i = 0; i < 5; ++i) run->D.at<double>(i) = t.distortion[i];
  int flags = cv::CALIB_USE_INTRINSIC_GUESS | cv::CALIB_ZERO_TANGENT_DIST | cv::CALIB_FIX_K3;
  if (!estimate_distortion) flags |= cv::CALIB_FIX_K1 | cv::CALIB_FIX_K2;
  std::vector<cv::Mat> rvecs, tvecs;
  const double rms = cv::calibrateCamera(object, image, cv::Size(t.width, t.height), run->K, run->D,
                                         rvecs, tvecs, flags);

  CameraCalibrationResult r;
  r.sensor = name;
  r.model = model;
  r.truth = t;
  r.estimated = t;
  r.estimated.fx = run->K.at<double>(0, 0);
  r.estimated.fy = run->K.at<double>(1, 1);
  r.estimated.cx = run->K.at<double>(0, 2);
  r.estimated.cy = run->K.at<double>(1, 2);
  for (int i = 0; i < 5; ++i) r.estimated.distortion[i] = run->D.at<double>(i);
  r.views = static_cast<int>(image.size());
  r.reprojection_rms_px = rms;
  r.fx_error_percent = 100.0 * (r.estimated.fx - t.fx) / t.fx;
  r.fy_error_percent = 100.0 * (r.estimated.fy - t.fy) / t.fy;
  r.cx_error_px = r.estimated.cx - t.cx;
  r.cy_error_px = r.estimated.cy - t.cy;
  r.corner_error_rms_px =
      run->corner_count > 0 ? std::sqrt(run->sum_sq_corner_error / run->corner_count) : 0.0;
  return r;
}

nlohmann::json CameraJson(const CameraCalibrationResult& r) {
  auto intrinsics = [](const core::CameraIntrinsics& k) {
    return nlohmann::json{{"fx", k.fx},
                          {"fy", k.fy},
                          {"cx", k.cx},
                          {"cy", k.cy},
                          {"distortion", k.distortion},
                          {"width", k.width},
                          {"height", k.height}};
  };
  return {{"sensor", r.sensor},
          {"model", r.model},
          {"views", r.views},
          {"truth", intrinsics(r.truth)},
          {"estimated", intrinsics(r.estimated)},
          {"reprojection_rms_px", r.reprojection_rms_px},
          {"fx_error_percent", r.fx_error_percent},
          {"fy_error_percent", r.fy_error_percent},
          {"cx_error_px", r.cx_error_px},
          {"cy_error_px", r.cy_error_px},
          {"corner_error_rms_px", r.corner_error_rms_px}};
}

nlohmann::json TransformJson(const core::Transform& X) {
  nlohmann::json R = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) R.push_back({X.linear()(i, 0), X.linear()(i, 1), X.linear()(i, 2)});
  const core::Vec3 t = X.translation();
  return {{"R", R}, {"t_m", {t.x(), t.y(), t.z()}}};
}

}  // namespace

void CalibrationStudyOptions::Validate() const {
  target.Validate();
  auto fail = [](const std::string& what) { throw core::Error("calibration study: " + what); };
  if (!(min_distance_m > 0 && max_distance_m <= 50 && min_distance_m < max_distance_m)) {
    fail("min_distance_m and max_distance_m must satisfy 0 < min < max <= 50, got " +
         std::to_string(min_distance_m) + " and " + std::to_string(max_distance_m));
  }
  if (!(max_tilt_deg >= 0 && max_tilt_deg <= 60)) {
    fail("max_tilt_deg must be in [0, 60], got " + std::to_string(max_tilt_deg));
  }
  if (!(max_roll_deg >= 0 && max_roll_deg <= 30)) {
    fail("max_roll_deg must be in [0, 30], got " + std::to_string(max_roll_deg));
  }
  if (!(min_square_px >= 2 && min_square_px <= 100)) {
    fail("min_square_px must be in [2, 100], got " + std::to_string(min_square_px));
  }
  if (!(heat_blur_sigma_m >= 0 && heat_blur_sigma_m <= 0.05)) {
    fail("heat_blur_sigma_m must be in [0, 0.05], got " + std::to_string(heat_blur_sigma_m));
  }
}

CalibrationStudyResult RunCalibrationStudy(const core::Scenario& scenario, int poses,
                                           const std::string& out_dir, int threads) {
  return RunCalibrationStudy(scenario, poses, out_dir, threads, CalibrationStudyOptions{});
}

namespace {

// The rig's first ToF and first thermal sensor, with their true intrinsics.
void FindCameras(const core::Scenario& scenario, const sensors::Rig& rig, CameraRun* tof,
                 CameraRun* thermal) {
  for (int i = 0; i < rig.size(); ++i) {
    const std::string& type = rig.presets()[i].type;
    if (type == "tof" && tof->index < 0) tof->index = i;
    if (type == "thermal" && thermal->index < 0) thermal->index = i;
  }
  if (tof->index < 0 || thermal->index < 0) {
    throw core::Error(scenario.rig.where,
                      "calibration study: the rig needs a tof and a thermal sensor");
  }
  tof->truth = rig.calibration().sensors[tof->index].intrinsics;
  thermal->truth = rig.calibration().sensors[thermal->index].intrinsics;
}

// What every view is rendered from: the world of the scenario plus the target, posed per view
// on top of its t = 0 pose, and the two cameras where the rig holds them at t = 0.
struct StudyScene {
  StudyScene(const core::Scenario& scenario, const sensors::Rig& rig, int tof_index,
             int thermal_index, const CalibrationStudyOptions& options)
      : world(scenes::BuildWorld(scenario, scenes::MaterialLibrary::Default())),
        base_pose(scenes::MakeScriptedMotion(world, scenario)->PoseAt(0)),
        target_actor(scenes::AddCalibrationTarget(options.target, &world)),
        ray_scene(world),
        medium(sensors::ParticipatingMedium::FromConfigs(scenario.media)),
        tof_camera(sensors::MakeSensor(rig.presets()[tof_index], medium, options.quality)),
        thermal_camera(sensors::MakeSensor(rig.presets()[thermal_index], medium, options.quality)),
        tof_workspace(tof_camera->MakeWorkspace()),
        thermal_workspace(thermal_camera->MakeWorkspace()),
        X_WS_tof(rig.X_WS(world, base_pose, tof_index)),
        X_WS_thermal(rig.X_WS(world, base_pose, thermal_index)) {}

  scenes::World world;
  scenes::WorldPose base_pose;
  int target_actor;
  scenes::RayScene ray_scene;
  sensors::ParticipatingMedium medium;
  std::unique_ptr<sensors::Sensor> tof_camera, thermal_camera;
  std::unique_ptr<sensors::SensorWorkspace> tof_workspace, thermal_workspace;
  core::Transform X_WS_tof, X_WS_thermal;
};

// The inner corners in OpenCV's board frame: x right, y down along the rows.
std::vector<cv::Point3f> BoardPoints(const scenes::CalibrationTargetSpec& target) {
  std::vector<cv::Point3f> board;
  for (int r = 0; r < target.inner_rows; ++r) {
    for (int c = 0; c < target.inner_cols; ++c) {
      board.emplace_back(static_cast<float>(c * target.square_m),
                         static_cast<float>(r * target.square_m), 0.0f);
    }
  }
  return board;
}

// Draws the target pose of view `i` that shows the whole board to both cameras.
CalibrationPose DrawPose(uint64_t seed, int i, const CalibrationStudyOptions& options,
                         const StudyScene& scene, const CameraRun& tof, const CameraRun& thermal) {
  const double deg = M_PI / 180.0;
  const core::CameraIntrinsics& kt = thermal.truth;
  CalibrationPose pose;
  for (int attempt = 0; attempt < kMaxTries; ++attempt) {
    core::Rng rng(core::HashKey(
        {seed, kPoseStreamTag, static_cast<uint64_t>(i), static_cast<uint64_t>(attempt)}));
    const double d = rng.Uniform(options.min_distance_m, options.max_distance_m);
    const double xn = rng.Uniform(-0.35, 0.35) * kt.width / kt.fx;
    const double yn = rng.Uniform(-0.35, 0.35) * kt.height / kt.fy;
    // Facing the thermal camera (T's x = camera x, T's y = camera up, T's z toward the
    // camera), then tilted about T's x and y and rolled about its normal.
    const core::Mat3 R_CT_facing = core::Vec3(1, -1, -1).asDiagonal();
    const core::Mat3 R_tilt =
        (Eigen::AngleAxisd(rng.Uniform(-1, 1) * options.max_tilt_deg * deg, core::Vec3::UnitX()) *
         Eigen::AngleAxisd(rng.Uniform(-1, 1) * options.max_tilt_deg * deg, core::Vec3::UnitY()) *
         Eigen::AngleAxisd(rng.Uniform(-1, 1) * options.max_roll_deg * deg, core::Vec3::UnitZ()))
            .toRotationMatrix();
    core::Transform X_CT = core::Transform::Identity();
    X_CT.linear() = R_CT_facing * R_tilt;
    X_CT.translation() = core::Vec3(xn * d, yn * d, d);
    const core::Transform X_WT = scene.X_WS_thermal * X_CT;
    if (BoardInside(options.target, X_WT, thermal.truth, scene.X_WS_thermal, 65,
                    options.min_square_px) &&
        BoardInside(options.target, X_WT, tof.truth, scene.X_WS_tof, 65, options.min_square_px)) {
      pose.X_WT = X_WT;
      pose.distance_m = X_CT.translation().norm();
      pose.tilt_deg = std::acos(std::clamp(
                          X_CT.linear().col(2).dot(-X_CT.translation().normalized()), -1.0, 1.0)) /
                      deg;
      return pose;
    }
  }
  throw core::Error(
      "calibration study: no pose of the " + std::to_string(options.target.inner_cols) + " x " +
      std::to_string(options.target.inner_rows) + " target fits both fields of view between " +
      std::to_string(options.min_distance_m) + " and " + std::to_string(options.max_distance_m) +
      " m; use a smaller target");
}

// Renders view `i` with one of the rig's cameras (ToF or thermal), each view from a fresh
// state, and returns its frame.
template <typename Frame>
Frame RenderView(const sensors::Sensor& camera, sensors::SensorWorkspace* workspace,
                 StudyScene* scene, const sensors::Rig& rig, int index,
                 const scenes::PoseSource& source, int i, uint64_t seed, int threads) {
  sensors::Exposure exposure;
  exposure.frame_index = i;
  exposure.seed = seed;
  exposure.sensor_id = static_cast<uint64_t>(index);
  sensors::SensorFrame frame;
  camera.Render(
      {&scene->world, &scene->ray_scene, &source,
       [&](const scenes::WorldPose& p) { return rig.X_WS(scene->world, p, index); }, threads},
      exposure, nullptr, workspace, &frame);
  return std::get<Frame>(std::move(frame));
}

// The ToF amplitude of view `i` (the NIR grey image) as 8 bits; counts its saturated pixels.
cv::Mat RenderToFView(StudyScene* scene, const sensors::Rig& rig, int tof_index,
                      const scenes::PoseSource& source, int i, uint64_t seed, int threads,
                      CalibrationPose* pose) {
  const core::ToFFrame tof_frame =
      RenderView<core::ToFFrame>(*scene->tof_camera, scene->tof_workspace.get(), scene, rig,
                                 tof_index, source, i, seed, threads);
  for (uint8_t v : tof_frame.saturated.values()) pose->tof_saturated_pixels += v != 0;
  const std::vector<float>& amp = tof_frame.amplitude_e.values();
  return ToU8(tof_frame.amplitude_e, Percentile(amp, 0.01), Percentile(amp, 0.995), false);
}

// The thermal apparent temperature of view `i` (counts in relative mode), with the
// heat-diffusion blur, as 8 bits (warm dark).
cv::Mat RenderThermalView(StudyScene* scene, const sensors::Rig& rig, int thermal_index,
                          const core::CameraIntrinsics& kt, const scenes::PoseSource& source, int i,
                          uint64_t seed, int threads, const CalibrationPose& pose,
                          double heat_blur_sigma_m) {
  const core::ThermalFrame thermal_frame =
      RenderView<core::ThermalFrame>(*scene->thermal_camera, scene->thermal_workspace.get(), scene,
                                     rig, thermal_index, source, i, seed, threads);
  core::ImageF signal(thermal_frame.width(), thermal_frame.height());
  for (int y = 0; y < signal.height(); ++y) {
    for (int x = 0; x < signal.width(); ++x) {
      signal.at(x, y) = thermal_frame.temperature_K.empty()
                            ? static_cast<float>(thermal_frame.counts.at(x, y))
                            : thermal_frame.temperature_K.at(x, y);
    }
  }
  // Out-of-range pixels take the coldest valid value before blurring.
  const float fill = static_cast<float>(Percentile(signal.values(), 0.0));
  for (float& v : signal.values()) {
    if (!std::isfinite(v)) v = fill;
  }
  const double z = (scene->X_WS_thermal.inverse() * pose.X_WT).translation().z();
  const double sigma_px = heat_blur_sigma_m * kt.fx / z;
  if (sigma_px > 0.05) {
    cv::Mat m(signal.height(), signal.width(), CV_32FC1, signal.data());
    cv::GaussianBlur(m, m, cv::Size(0, 0), sigma_px, sigma_px, cv::BORDER_REPLICATE);
  }
  return ToU8(signal, Percentile(signal.values(), 0.005), Percentile(signal.values(), 0.995), true);
}

// Corners found in one camera's image, compared with the true projections of the target's
// corners (corners_T); adds them to the camera's run. Returns the RMS error in pixels.
double ScoreCorners(const std::vector<cv::Point2f>& found, const core::Transform& X_WS,
                    const core::Transform& X_WT, const std::vector<core::Vec3>& corners_T,
                    CameraRun* run) {
  double sum_sq = 0;
  for (std::size_t k = 0; k < found.size(); ++k) {
    core::Vec2 px;
    TOFIR_CHECK(ProjectWorld(run->truth, X_WS, X_WT * corners_T[k], &px));
    sum_sq += (px - core::Vec2(found[k].x, found[k].y)).squaredNorm();
  }
  run->sum_sq_corner_error += sum_sq;
  run->corner_count += static_cast<int>(found.size());
  run->corners.push_back(found);
  return found.empty() ? 0.0 : std::sqrt(sum_sq / static_cast<double>(found.size()));
}

void WritePoseImages(const std::filesystem::path& out, int i, const cv::Mat& tof_u8,
                     const cv::Mat& thermal_u8) {
  char name[64];
  std::snprintf(name, sizeof(name), "pose_%03d", i);
  io::WritePng8((out / "poses" / (std::string(name) + "_tof.png")).string(), FromMat(tof_u8));
  io::WritePng8((out / "poses" / (std::string(name) + "_thermal.png")).string(),
                FromMat(thermal_u8));
}

// The extrinsics from the poses both cameras found, with the intrinsics held fixed, and their
// error against the truth.
void CalibrateExtrinsics(const std::vector<cv::Point3f>& board,
                         const core::SensorCalibration& tof_cal,
                         const core::SensorCalibration& thermal_cal, CameraRun* tof,
                         CameraRun* thermal, CalibrationStudyResult* result) {
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image_tof, image_thermal;
  for (int i = 0; i < result->poses; ++i) {
    if (tof->corners[i].empty() || thermal->corners[i].empty()) continue;
    object.push_back(board);
    image_tof.push_back(tof->corners[i]);
    image_thermal.push_back(thermal->corners[i]);
  }
  result->stereo_views = static_cast<int>(object.size());
  if (result->stereo_views < 1) {
    throw core::Error("calibration study: no pose was found by both cameras; use more poses");
  }
  cv::Mat R, T, E, F;
  result->stereo_rms_px = cv::stereoCalibrate(
      object, image_tof, image_thermal, tof->K, tof->D, thermal->K, thermal->D,
      cv::Size(tof->truth.width, tof->truth.height), R, T, E, F, cv::CALIB_FIX_INTRINSIC,
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-9));
  result->X_thermal_tof_estimated = FromCv(R, T);
  result->X_thermal_tof_true = thermal_cal.X_RS.inverse() * tof_cal.X_RS;
  result->translation_error_mm = 1000.0 * (result->X_thermal_tof_estimated.translation() -
                                           result->X_thermal_tof_true.translation())
                                              .norm();
  result->rotation_error_deg = AngleDeg(result->X_thermal_tof_estimated.linear() *
                                        result->X_thermal_tof_true.linear().transpose());
}

// report.json
nlohmann::json ReportJson(const core::Scenario& scenario, const CalibrationStudyOptions& options,
                          const CalibrationStudyResult& result) {
  nlohmann::json pose_json = nlohmann::json::array();
  for (const CalibrationPose& p : result.pose_list) {
    pose_json.push_back({{"distance_m", p.distance_m},
                         {"tilt_deg", p.tilt_deg},
                         {"found_tof", p.found_tof},
                         {"found_thermal", p.found_thermal},
                         {"tof_saturated_pixels", p.tof_saturated_pixels},
                         {"tof_corner_error_rms_px", p.tof_corner_error_rms_px},
                         {"thermal_corner_error_rms_px", p.thermal_corner_error_rms_px},
                         {"X_WT", TransformJson(p.X_WT)}});
  }
  const scenes::CalibrationTargetSpec& spec = options.target;
  return {{"scenario", scenario.source},
          {"poses", result.poses},
          {"stereo_views", result.stereo_views},
          {"target",
           {{"inner_rows", spec.inner_rows},
            {"inner_cols", spec.inner_cols},
            {"square_m", spec.square_m},
            {"border_m", spec.border_m},
            {"heat_blur_sigma_m", options.heat_blur_sigma_m}}},
          {"estimate_distortion", options.estimate_distortion},
          {"tof", CameraJson(result.tof)},
          {"thermal", CameraJson(result.thermal)},
          {"extrinsics",
           {{"frame", "ToF camera in the thermal camera: p_thermal = R p_tof + t"},
            {"truth", TransformJson(result.X_thermal_tof_true)},
            {"estimated", TransformJson(result.X_thermal_tof_estimated)},
            {"translation_error_mm", result.translation_error_mm},
            {"rotation_error_deg", result.rotation_error_deg},
            {"stereo_rms_px", result.stereo_rms_px}}},
          {"pose_list", pose_json}};
}

}  // namespace

CalibrationStudyResult RunCalibrationStudy(const core::Scenario& scenario, int poses,
                                           const std::string& out_dir, int threads,
                                           const CalibrationStudyOptions& options) {
  namespace fs = std::filesystem;
  options.Validate();
  if (poses < 3 || poses > 1000) {
    throw core::Error("calibration study: --poses must be in [3, 1000], got " +
                      std::to_string(poses));
  }

  // The two cameras, the scene and the board.
  const sensors::Rig rig(scenario);
  CameraRun tof, thermal;
  FindCameras(scenario, rig, &tof, &thermal);
  const core::SensorCalibration& tof_cal = rig.calibration().sensors[tof.index];
  const core::SensorCalibration& thermal_cal = rig.calibration().sensors[thermal.index];
  StudyScene scene(scenario, rig, tof.index, thermal.index, options);
  const std::vector<core::Vec3> corners_T = scenes::CalibrationTargetCorners(options.target);
  const cv::Size pattern(options.target.inner_cols, options.target.inner_rows);
  const std::vector<cv::Point3f> board = BoardPoints(options.target);

  std::error_code ec;
  const fs::path out(out_dir);
  fs::create_directories(out / "poses", ec);
  if (ec) throw core::Error(core::Location{out_dir, 0, 0}, "cannot create folder: " + ec.message());

  CalibrationStudyResult result;
  result.poses = poses;
  for (int i = 0; i < poses; ++i) {
    // A pose of the target that both cameras see whole.
    CalibrationPose pose = DrawPose(scenario.seed, i, options, scene, tof, thermal);
    scenes::WorldPose world_pose = scene.base_pose;
    scenes::PoseCalibrationTarget(scene.target_actor, pose.X_WT, &world_pose);
    const FixedPoseSource source(world_pose);

    // Both images.
    const cv::Mat tof_u8 =
        RenderToFView(&scene, rig, tof.index, source, i, scenario.seed, threads, &pose);
    const cv::Mat thermal_u8 =
        RenderThermalView(&scene, rig, thermal.index, thermal.truth, source, i, scenario.seed,
                          threads, pose, options.heat_blur_sigma_m);

    // Detect, and compare with the true projections of the corners.
    std::vector<cv::Point2f> found_tof, found_thermal;
    pose.found_tof = DetectCorners(tof_u8, pattern, &found_tof);
    pose.found_thermal = DetectCorners(thermal_u8, pattern, &found_thermal);
    pose.tof_corner_error_rms_px =
        ScoreCorners(found_tof, scene.X_WS_tof, pose.X_WT, corners_T, &tof);
    pose.thermal_corner_error_rms_px =
        ScoreCorners(found_thermal, scene.X_WS_thermal, pose.X_WT, corners_T, &thermal);

    if (options.write_images) WritePoseImages(out, i, tof_u8, thermal_u8);
    result.pose_list.push_back(pose);
  }

  // Intrinsics per camera, then the extrinsics from the poses both cameras found.
  result.tof = Calibrate(tof_cal.name, tof_cal.model, board, options.estimate_distortion, &tof);
  result.thermal =
      Calibrate(thermal_cal.name, thermal_cal.model, board, options.estimate_distortion, &thermal);
  CalibrateExtrinsics(board, tof_cal, thermal_cal, &tof, &thermal, &result);

  io::WriteFileAtomic((out / "report.json").string(),
                      ReportJson(scenario, options, result).dump(2) + "\n");
  return result;
}

}  // namespace tofir::eval
