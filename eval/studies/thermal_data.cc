#include "eval/studies/thermal_data.h"

#include <algorithm>
#include <filesystem>
#include <limits>

#include <nlohmann/json.hpp>

#include "core/error.h"

namespace tofir::eval {
namespace fs = std::filesystem;
namespace {

// The thermal sensor of a frame folder: the first "<name>_cK.png" or "<name>_counts.png".
bool FindThermal(const fs::path& dir, std::string* sensor, bool* relative) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  for (const std::string& n : names) {
    for (const auto& [suffix, rel] :
         {std::pair{"_cK.png", false}, std::pair{"_counts.png", true}}) {
      const std::string s = suffix;
      if (n.size() > s.size() && n.compare(n.size() - s.size(), s.size(), s) == 0) {
        *sensor = n.substr(0, n.size() - s.size());
        *relative = rel;
        return true;
      }
    }
  }
  return false;
}

}  // namespace

static void ReadImages(const fs::path& dir, ThermalFrameData* frame);
static void ReadPeople(const std::string& frame_dir, ThermalFrameData* frame);

std::string ThermalFrameData::Environment() const {
  return scenario.find("office") != std::string::npos ? "office" : "tunnel";
}

std::vector<std::string> ListThermalFrames(const std::string& dataset_dir) {
  std::vector<std::string> thermal;
  std::string sensor;
  bool relative = false;
  for (const std::string& d : ListFrameDirs(dataset_dir)) {
    if (FindThermal(d, &sensor, &relative)) thermal.push_back(d);
  }
  if (thermal.empty()) {
    throw core::Error(dataset_dir + ": no thermal frames (no frames/*/<sensor>_cK.png or " +
                      "<sensor>_counts.png; does the rig have a thermal camera?)");
  }
  return thermal;
}

ThermalFrameData LoadThermalFrame(const std::string& frame_dir, bool images) {
  ThermalFrameData f;
  const fs::path dir(frame_dir);
  if (!FindThermal(dir, &f.sensor, &f.relative)) {
    throw core::Error(frame_dir + ": no thermal image (<sensor>_cK.png or _counts.png)");
  }
  if (images) ReadImages(dir, &f);
  ReadPeople(frame_dir, &f);
  return f;
}

static void ReadImages(const fs::path& dir, ThermalFrameData* frame) {
  ThermalFrameData& f = *frame;
  // Image: centi-Kelvin (0 = invalid) to C, or counts.
  const cv::Mat raw = ReadFramePng16(dir / (f.sensor + (f.relative ? "_counts.png" : "_cK.png")));
  f.image = cv::Mat(raw.size(), CV_32F);
  for (int y = 0; y < raw.rows; ++y) {
    const uint16_t* in = raw.ptr<uint16_t>(y);
    float* out = f.image.ptr<float>(y);
    for (int x = 0; x < raw.cols; ++x) {
      if (f.relative) {
        out[x] = in[x];
      } else {
        out[x] = in[x] == 0 ? std::numeric_limits<float>::quiet_NaN()
                            : static_cast<float>(in[x] * 0.01 - 273.15);
      }
    }
  }
  f.instance = ReadFramePng16(dir / "gt" / (f.sensor + "_instance.png"));
  if (f.instance.size() != f.image.size()) {
    throw core::Error((dir / "gt" / (f.sensor + "_instance.png")).string() +
                      ": size differs from the thermal image");
  }
}

static void ReadPeople(const std::string& frame_dir, ThermalFrameData* frame) {
  ThermalFrameData& f = *frame;
  // labels.json: frame index, scenario, people in the thermal camera.
  nlohmann::json labels;
  static_cast<DatasetFrame&>(f) = ReadDatasetFrame(frame_dir, &labels);
  try {
    for (const auto& p : labels.at("people")) {
      ThermalPersonLabel person;
      person.instance_id = p.at("instance_id").get<int>();
      person.name = p.value("name", "");
      person.pose = p.value("pose", "");
      const auto s = p.at("sensors").find(f.sensor);
      if (s != p.at("sensors").end()) {
        person.visible_fraction = s->at("visible_fraction").get<double>();
        person.visible_pixels = s->at("visible_pixels").get<int>();
      }
      f.people.push_back(person);
    }
  } catch (const nlohmann::json::exception& e) {
    throw core::Error((fs::path(frame_dir) / "labels.json").string() + ": " + e.what());
  }
}

}  // namespace tofir::eval
