#include "eval/studies/range_data.h"

#include <algorithm>
#include <filesystem>
#include <limits>
#include <map>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/math.h"
#include "core/progress.h"
#include "eval/dataset/calibration_file.h"
#include "sensor_models/rig/sensor_preset.h"

namespace tofir::eval {
namespace fs = std::filesystem;
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

std::string DepthFile(const fs::path& dir, const std::string& tof_sensor) {
  return (dir / (tof_sensor + "_depth_mm.png")).string();
}

}  // namespace

core::ImageF PointsFromDepth(const cv::Mat& depth_mm, const core::CameraIntrinsics& k) {
  core::ImageF points(depth_mm.cols, depth_mm.rows, 3, kNaN);
  for (int y = 0; y < depth_mm.rows; ++y) {
    const uint16_t* z_mm = depth_mm.ptr<uint16_t>(y);
    for (int x = 0; x < depth_mm.cols; ++x) {
      if (z_mm[x] == 0) continue;
      const core::Vec3 d = k.RayDirection(core::Vec2(x, y));
      const core::Vec3 p = (z_mm[x] * 1e-3) * d / d.z();
      for (int c = 0; c < 3; ++c) points.at(x, y, c) = static_cast<float>(p[c]);
    }
  }
  return points;
}

namespace {

core::ImageU16 ToImageU16(const cv::Mat& m) {
  core::ImageU16 image(m.cols, m.rows);
  for (int y = 0; y < m.rows; ++y) {
    const uint16_t* row = m.ptr<uint16_t>(y);
    std::copy(row, row + m.cols, &image.at(0, y));
  }
  return image;
}

}  // namespace

core::SensorCalibration RequireSensor(const core::RigCalibration& rig, const std::string& path,
                                      const std::string& name) {
  const core::SensorCalibration* s = rig.Find(name);
  if (s == nullptr) throw core::Error(path + ": believed." + name + ": missing");
  return *s;
}

void RequireSize(int w, int h, const std::string& path, int width, int height,
                 const std::string& reference) {
  if (w != width || h != height) {
    throw core::Error(path + ": " + std::to_string(w) + "x" + std::to_string(h) + " pixels, but " +
                      reference + " has " + std::to_string(width) + "x" + std::to_string(height));
  }
}

double ToFUnambiguousRange_m(const core::SensorCalibration& tof) {
  return core::kSpeedOfLight_mps /
         (2e6 * sensors::LoadSensorPreset(tof.model).Number("modulation_mhz"));
}

std::string ReadThermalImage(const std::string& frame_dir, const std::string& sensor,
                             core::ThermalFrame* frame) {
  const fs::path dir(frame_dir);
  const std::string cK_path = (dir / (sensor + "_cK.png")).string();
  const std::string counts_path = (dir / (sensor + "_counts.png")).string();
  if (fs::exists(cK_path)) {
    // Centi-Kelvin, 0 where the camera gave no temperature.
    const cv::Mat cK = ReadFramePng16(cK_path);
    frame->mode = core::ThermalMode::kRadiometric;
    frame->temperature_K = core::ImageF(cK.cols, cK.rows);
    for (int y = 0; y < cK.rows; ++y) {
      const uint16_t* in = cK.ptr<uint16_t>(y);
      for (int x = 0; x < cK.cols; ++x) {
        frame->temperature_K.at(x, y) = in[x] == 0 ? kNaN : static_cast<float>(in[x] * 0.01);
      }
    }
    return cK_path;
  }
  if (fs::exists(counts_path)) {
    frame->mode = core::ThermalMode::kRelative;
    frame->counts = ToImageU16(ReadFramePng16(counts_path));
    return counts_path;
  }
  return "";
}

namespace {

// The person's view in the depth sensor: its visible share and whether its box touches the
// border of a width x height image (labels.json box_xywh_px is null when nothing is visible).
void ReadDepthView(const nlohmann::json& person, const std::string& depth_sensor, int width,
                   int height, RangePersonTruth* out) {
  const auto sensors = person.find("sensors");
  if (sensors == person.end() || !sensors->contains(depth_sensor)) return;
  const nlohmann::json& view = sensors->at(depth_sensor);
  out->visible_fraction = view.at("visible_fraction").get<double>();
  const nlohmann::json& box = view.at("box_xywh_px");
  if (box.is_null()) return;
  const int x = box.at(0).get<int>(), y = box.at(1).get<int>();
  out->truncated =
      x <= 0 || y <= 0 || x + box.at(2).get<int>() >= width || y + box.at(3).get<int>() >= height;
}

std::vector<RangePersonTruth> ReadPeople(const nlohmann::json& labels,
                                         const std::string& labels_path,
                                         const std::string& depth_sensor,
                                         const core::CameraIntrinsics& depth) {
  std::vector<RangePersonTruth> people;
  try {
    for (const auto& p : labels.at("people")) {
      RangePersonTruth person;
      person.instance_id = p.at("instance_id").get<int>();
      person.name = p.value("name", "");
      person.pose = p.value("pose", "");
      person.carrying = p.value("carrying", "none");
      ReadDepthView(p, depth_sensor, depth.width, depth.height, &person);
      const auto& centre = p.at("box3d_rig").at("center_m");
      person.position_R = core::Vec3(centre.at(0).get<double>(), centre.at(1).get<double>(),
                                     centre.at(2).get<double>());
      people.push_back(person);
    }
  } catch (const nlohmann::json::exception& e) {
    throw core::Error(labels_path + ": " + e.what());
  }
  return people;
}

}  // namespace

std::vector<std::string> ListRangeFrames(const std::string& dataset_dir,
                                         const std::string& tof_sensor) {
  std::vector<std::string> range;
  for (const std::string& d : ListFrameDirs(dataset_dir)) {
    if (fs::exists(DepthFile(d, tof_sensor))) range.push_back(d);
  }
  if (range.empty()) {
    throw core::Error(dataset_dir + ": no range frames (no frames/*/" + tof_sensor +
                      "_depth_mm.png; does the rig have a ToF camera named " + tof_sensor + "?)");
  }
  return range;
}

RangeFrameData LoadRangeFrame(const std::string& frame_dir, const std::string& tof_sensor,
                              const std::string& thermal_sensor, const std::string& calibration) {
  const fs::path dir(frame_dir);
  RangeFrameData f;
  // labels.json: the frame keys, its time and the people.
  nlohmann::json labels;
  static_cast<DatasetFrame&>(f) = ReadDatasetFrame(frame_dir, &labels);
  const std::string labels_path = (dir / "labels.json").string();
  try {
    f.time_s = labels.at("time_s").get<double>();
  } catch (const nlohmann::json::exception& e) {
    throw core::Error(labels_path + ": " + e.what());
  }

  // The believed calibration of the ToF camera.
  const std::string calibration_path =
      calibration.empty() ? (dir / "calibration.yaml").string() : calibration;
  const core::RigCalibration believed = ReadCalibrationFile(calibration_path, "believed");
  f.tof = RequireSensor(believed, calibration_path, tof_sensor);
  f.people = ReadPeople(labels, labels_path, tof_sensor, f.tof.intrinsics);

  // ToF depth to points, and the instance image of the same pixels.
  const std::string depth_path = DepthFile(dir, tof_sensor);
  const cv::Mat depth_mm = ReadFramePng16(depth_path);
  RequireSize(depth_mm.cols, depth_mm.rows, depth_path, f.tof.intrinsics.width,
              f.tof.intrinsics.height, calibration_path + " believed." + tof_sensor);
  f.points_C = PointsFromDepth(depth_mm, f.tof.intrinsics);
  const std::string instance_path = (dir / "gt" / (tof_sensor + "_instance.png")).string();
  const cv::Mat instance = ReadFramePng16(instance_path);
  RequireSize(instance.cols, instance.rows, instance_path, depth_mm.cols, depth_mm.rows,
              depth_path);
  f.instance = ToImageU16(instance);

  // The thermal image and its believed calibration, when the frame has one.
  const std::string thermal_path = ReadThermalImage(frame_dir, thermal_sensor, &f.thermal_frame);
  if (!thermal_path.empty()) {
    f.thermal = RequireSensor(believed, calibration_path, thermal_sensor);
    const bool radiometric = f.thermal_frame.mode == core::ThermalMode::kRadiometric;
    const core::ImageF& t = f.thermal_frame.temperature_K;
    const core::ImageU16& c = f.thermal_frame.counts;
    RequireSize(radiometric ? t.width() : c.width(), radiometric ? t.height() : c.height(),
                thermal_path, f.thermal->intrinsics.width, f.thermal->intrinsics.height,
                calibration_path + " believed." + thermal_sensor);
    f.thermal_frame.frame_index = f.frame_index;
    f.thermal_frame.time_s = f.time_s;
  }
  return f;
}

core::Image<int> PersonOfPixel(const RangeFrameData& frame) {
  std::map<int, int> person_of_instance;
  for (std::size_t i = 0; i < frame.people.size(); ++i) {
    person_of_instance[frame.people[i].instance_id] = static_cast<int>(i);
  }
  core::Image<int> person(frame.instance.width(), frame.instance.height(), 1, -1);
  for (std::size_t i = 0; i < frame.instance.size(); ++i) {
    const auto it = person_of_instance.find(frame.instance.values()[i]);
    if (it != person_of_instance.end()) person.values()[i] = it->second;
  }
  return person;
}

namespace {

// The floor is the world's z = 0 (every tofir world stands on it).
core::Transform RigOverFloor(const std::string& frame_dir) {
  nlohmann::json labels;
  ReadDatasetFrame(frame_dir, &labels);
  try {
    const nlohmann::json& rig = labels.at("rig_in_world");
    const std::vector<double> t = rig.at("t_m").get<std::vector<double>>();
    const std::vector<double> rpy = rig.at("rpy_deg").get<std::vector<double>>();
    return core::MakeTransform(core::Vec3(0, 0, t.at(2)), core::Vec3(rpy.at(0), rpy.at(1), 0));
  } catch (const std::exception&) {
    throw core::Error((std::filesystem::path(frame_dir) / "labels.json").string() +
                      ": rig_in_world must hold t_m and rpy_deg, three numbers each");
  }
}

}  // namespace

bool AllHaveThermal(const std::vector<SplitRangeFrame>& frames) {
  for (const SplitRangeFrame& f : frames) {
    if (!f.data.thermal) return false;
  }
  return true;
}

std::vector<SplitRangeFrame> LoadSplitRangeFrames(const std::vector<std::string>& data_dirs,
                                                  const std::string& tof_sensor,
                                                  const std::string& thermal_sensor, bool progress,
                                                  const std::string& calibration) {
  std::vector<std::string> dirs;
  std::vector<Split> split;
  ReadDatasetSplit(
      data_dirs, [&tof_sensor](const std::string& d) { return ListRangeFrames(d, tof_sensor); },
      &dirs, &split);
  std::vector<SplitRangeFrame> frames;
  core::Progress bar("reading range frames", static_cast<int64_t>(dirs.size()), "frames",
                     progress ? stderr : nullptr);
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    SplitRangeFrame f;
    f.data = LoadRangeFrame(dirs[i], tof_sensor, thermal_sensor, calibration);
    f.split = split[i];
    f.X_FR = RigOverFloor(dirs[i]);
    f.person = PersonOfPixel(f.data);
    frames.push_back(std::move(f));
    bar.Advance();
  }
  return frames;
}

}  // namespace tofir::eval
