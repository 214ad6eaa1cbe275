#include "eval/studies/calibration_refinement.h"

#include <cstdio>
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/progress.h"
#include "detector/registration/thermal_edges.h"
#include "eval/dataset/calibration_file.h"
#include "eval/studies/dataset_frames.h"
#include "eval/studies/range_data.h"

namespace tofir::eval {
namespace fs = std::filesystem;
namespace {

// The frame folders to use: every one holding the ToF depth, or max_frames of them evenly spaced.
std::vector<std::string> SelectFrames(const CalibrationRefinementOptions& options) {
  const std::vector<std::string> all = ListRangeFrames(options.data_dir, options.tof_sensor);
  if (options.max_frames <= 0 || options.max_frames >= static_cast<int>(all.size())) return all;
  std::vector<std::string> chosen;
  for (int i = 0; i < options.max_frames; ++i) {
    chosen.push_back(all[static_cast<std::size_t>(i) * all.size() / options.max_frames]);
  }
  return chosen;
}

bool SameSensor(const core::SensorCalibration& a, const core::SensorCalibration& b) {
  const core::CameraIntrinsics &i = a.intrinsics, &j = b.intrinsics;
  return i.width == j.width && i.height == j.height && i.fx == j.fx && i.fy == j.fy &&
         i.cx == j.cx && i.cy == j.cy && i.distortion == j.distortion &&
         a.X_RS.matrix() == b.X_RS.matrix();
}

// A 16-bit image of the frame scaled to float (value * scale), or empty when the file is absent.
core::ImageF OptionalImage(const std::string& path, float scale, int width, int height) {
  if (!fs::exists(path)) return {};
  const cv::Mat m = ReadFramePng16(path);
  RequireSize(m.cols, m.rows, path, width, height, "the depth image");
  core::ImageF image(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) image.at(x, y) = m.at<uint16_t>(y, x) * scale;
  }
  return image;
}

// The offset B (mean of the four buckets, DN) when the frame has every bucket image.
core::ImageF Offset(const fs::path& dir, const std::string& sensor, int width, int height) {
  core::ImageF offset(width, height, 1, 0.0f);
  for (int k = 0; k < 4; ++k) {
    const core::ImageF bucket = OptionalImage(
        (dir / (sensor + "_bucket" + std::to_string(k) + ".png")).string(), 0.25f, width, height);
    if (bucket.empty()) return {};
    for (std::size_t i = 0; i < offset.size(); ++i) offset.values()[i] += bucket.values()[i];
  }
  return offset;
}

// The ToF measurements of a frame: the depth as points through the believed intrinsics, and
// the confidence (x 65535 in the file), amplitude and buckets (DN) where the frame has them.
// The unambiguous range comes from the preset.
detector::ToFMeasurements ReadToF(const fs::path& dir, const std::string& sensor,
                                  const cv::Mat& depth_mm, const core::CameraIntrinsics& k,
                                  double unambiguous_range_m) {
  detector::ToFMeasurements tof;
  tof.intrinsics = k;
  tof.points_C = PointsFromDepth(depth_mm, k);
  tof.confidence =
      OptionalImage((dir / (sensor + "_confidence.png")).string(), 1.0f / 65535, k.width, k.height);
  tof.amplitude =
      OptionalImage((dir / (sensor + "_amplitude.png")).string(), 1.0f, k.width, k.height);
  tof.offset = Offset(dir, sensor, k.width, k.height);
  tof.unambiguous_range_m = unambiguous_range_m;
  return tof;
}

// The thermal image as floats (apparent temperature or counts) of the size the calibration says.
core::ImageF ThermalImage(const core::ThermalFrame& frame, const std::string& path,
                          const core::CameraIntrinsics& intrinsics) {
  core::ImageF image = frame.temperature_K;
  if (frame.mode == core::ThermalMode::kRelative) {
    image = core::ImageF(frame.counts.width(), frame.counts.height());
    for (std::size_t i = 0; i < image.size(); ++i) image.values()[i] = frame.counts.values()[i];
  }
  RequireSize(image.width(), image.height(), path, intrinsics.width, intrinsics.height,
              "the calibration");
  return image;
}

// One frame's measurements, or false when it has no thermal image. The frame's believed and true
// calibrations must equal the first frame's (*believed, *truth; set by the first frame).
bool LoadFrame(const std::string& frame_dir, const CalibrationRefinementOptions& options,
               core::RigCalibration* believed, core::RigCalibration* truth,
               std::string* first_calibration, detector::RegistrationFrame* frame) {
  const fs::path dir(frame_dir);
  const std::string calibration_path = (dir / "calibration.yaml").string();
  const core::RigCalibration frame_believed = ReadCalibrationFile(calibration_path, "believed");
  const core::RigCalibration frame_truth = ReadCalibrationFile(calibration_path, "true");
  const core::SensorCalibration tof =
      RequireSensor(frame_believed, calibration_path, options.tof_sensor);
  const core::SensorCalibration thermal =
      RequireSensor(frame_believed, calibration_path, options.thermal_sensor);
  if (first_calibration->empty()) {
    *believed = frame_believed;
    *truth = frame_truth;
    *first_calibration = calibration_path;
  } else {
    for (const std::string& name : {options.tof_sensor, options.thermal_sensor}) {
      if (!SameSensor(*frame_believed.Find(name), *believed->Find(name))) {
        throw core::Error(calibration_path + ": believed." + name + " differs from " +
                          *first_calibration + "; refine one rig calibration at a time");
      }
    }
  }

  core::ThermalFrame thermal_frame;
  const std::string thermal_path =
      ReadThermalImage(frame_dir, options.thermal_sensor, &thermal_frame);
  if (thermal_path.empty()) return false;

  const std::string depth_path = (dir / (options.tof_sensor + "_depth_mm.png")).string();
  const cv::Mat depth_mm = ReadFramePng16(depth_path);
  RequireSize(depth_mm.cols, depth_mm.rows, depth_path, tof.intrinsics.width, tof.intrinsics.height,
              calibration_path + " believed." + options.tof_sensor);
  frame->tof_edges = detector::ToFEdgePoints(
      ReadToF(dir, options.tof_sensor, depth_mm, tof.intrinsics, ToFUnambiguousRange_m(tof)),
      options.edges);
  frame->thermal_edges =
      detector::ThermalEdgeMap(ThermalImage(thermal_frame, thermal_path, thermal.intrinsics));
  return true;
}

// ToF camera -> thermal camera.
core::Transform ThermalFromToF(const core::RigCalibration& rig, const std::string& tof,
                               const std::string& thermal) {
  return rig.Find(thermal)->X_RS.inverse() * rig.Find(tof)->X_RS;
}

nlohmann::json Vector(const core::Vec3& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json ErrorJson(const ExtrinsicError& e) {
  return {{"translation_m", Vector(e.translation_m)},
          {"translation_norm_m", e.translation_m.norm()},
          {"rotation_deg", e.rotation_deg}};
}

}  // namespace

ExtrinsicError ExtrinsicErrorOf(const core::RigCalibration& estimate,
                                const core::RigCalibration& truth, const std::string& tof_sensor,
                                const std::string& thermal_sensor) {
  // The estimated thermal camera in the true thermal camera's frame, both placed from the ToF.
  const core::Transform X_TC_true = ThermalFromToF(truth, tof_sensor, thermal_sensor);
  const core::Transform X_TC_estimate = ThermalFromToF(estimate, tof_sensor, thermal_sensor);
  const core::Transform X_TtrueTestimate = X_TC_true * X_TC_estimate.inverse();
  ExtrinsicError error;
  error.translation_m = X_TtrueTestimate.translation();
  error.rotation_deg = core::RadToDeg(Eigen::AngleAxisd(X_TtrueTestimate.linear()).angle());
  return error;
}

CalibrationRefinement RefineCalibration(const CalibrationRefinementOptions& options) {
  const std::vector<std::string> dirs = SelectFrames(options);
  CalibrationRefinement out;
  out.frames_listed = static_cast<int>(dirs.size());
  std::vector<detector::RegistrationFrame> frames;
  std::string first_calibration;
  {
    core::Progress bar("reading frames", static_cast<int64_t>(dirs.size()), "frames",
                       options.progress ? stderr : nullptr);
    for (const std::string& dir : dirs) {
      detector::RegistrationFrame frame;
      if (LoadFrame(dir, options, &out.believed, &out.truth, &first_calibration, &frame)) {
        out.edge_points += static_cast<int64_t>(frame.tof_edges.size());
        frames.push_back(std::move(frame));
      }
      bar.Advance();
    }
  }
  out.frames_used = static_cast<int>(frames.size());
  if (frames.empty()) {
    throw core::Error(options.data_dir + ": no frame has a thermal image of sensor " +
                      options.thermal_sensor + " (" + options.thermal_sensor + "_cK.png or " +
                      options.thermal_sensor + "_counts.png)");
  }
  if (out.edge_points == 0) {
    throw core::Error(options.data_dir + ": the ToF frames show no depth edge to align");
  }

  const core::SensorCalibration& thermal = *out.believed.Find(options.thermal_sensor);
  const core::Transform X_TC =
      ThermalFromToF(out.believed, options.tof_sensor, options.thermal_sensor);
  out.result = detector::RefineExtrinsics(
      frames, thermal.intrinsics, X_TC, options.refinement,
      [&options](const detector::RefinementLevel& level) {
        if (!options.progress) return;
        std::fprintf(stderr,
                     "refine-calibration: radius %.0f px: score %.4f -> %.4f (%d evaluations)\n",
                     level.radius_px, level.score_before, level.score_after, level.evaluations);
      });
  // Evaluation only: what the objective gives the true extrinsics.
  out.score_true =
      detector::EdgeAlignment(frames, thermal.intrinsics, options.refinement.radii_px.back(),
                              options.refinement.threads)
          .Score(ThermalFromToF(out.truth, options.tof_sensor, options.thermal_sensor));
  out.refined = out.believed;
  for (core::SensorCalibration& s : out.refined.sensors) {
    if (s.name == options.thermal_sensor) s.X_RS = s.X_RS * out.result.correction.Delta();
  }
  return out;
}

nlohmann::json RefinementSummary(const CalibrationRefinement& r,
                                 const CalibrationRefinementOptions& options) {
  const detector::ExtrinsicRefinement& result = r.result;
  nlohmann::json levels = nlohmann::json::array();
  for (const detector::RefinementLevel& l : result.levels) {
    levels.push_back({{"radius_px", l.radius_px},
                      {"score_before", l.score_before},
                      {"score_after", l.score_after},
                      {"evaluations", l.evaluations}});
  }
  const core::Mat3 R_RT = r.believed.Find(options.thermal_sensor)->X_RS.linear();
  const detector::ExtrinsicCorrection& c = result.correction;
  const auto& s = result.sensitivity;
  nlohmann::json summary = {
      {"data", options.data_dir},
      {"sensors", {{"tof", options.tof_sensor}, {"thermal", options.thermal_sensor}}},
      {"frames", {{"listed", r.frames_listed}, {"used", r.frames_used}}},
      {"tof_edge_points", r.edge_points},
      {"parameters", detector::ParameterName(options.refinement.parameters)},
      {"objective",
       {{"before", result.score_before},
        {"after", result.score_after},
        {"at_true", r.score_true},
        {"levels", levels}}},
      {"improved", result.improved},
      {"correction",
       {{"rotation_deg", Vector(c.rotation_deg)},
        {"rotation_angle_deg", c.rotation_deg.norm()},
        {"translation_m", Vector(c.translation_m)},
        {"translation_rig_m", Vector(R_RT * c.translation_m)}}},
      {"sensitivity",
       {{"rotation_per_0.25deg", {s[0], s[1], s[2]}}, {"translation_per_1cm", {s[3], s[4], s[5]}}}},
  };
  // Evaluation only: the refinement never read the truth.
  summary["vs_true"] = {
      {"believed", ErrorJson(ExtrinsicErrorOf(r.believed, r.truth, options.tof_sensor,
                                              options.thermal_sensor))},
      {"refined", ErrorJson(ExtrinsicErrorOf(r.refined, r.truth, options.tof_sensor,
                                             options.thermal_sensor))}};
  return summary;
}

}  // namespace tofir::eval
