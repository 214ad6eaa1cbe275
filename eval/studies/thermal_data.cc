#include "eval/studies/thermal_data.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "core/rng.h"
#include "eval/dataset/dataset_manifest.h"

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

cv::Mat ReadPng16(const fs::path& path) {
  if (!fs::exists(path)) throw core::Error(path.string() + ": file missing");
  cv::Mat m = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  if (m.empty() || m.type() != CV_16U) {
    throw core::Error(path.string() + ": not a 16-bit single-channel PNG");
  }
  return m;
}

}  // namespace

static void ReadImages(const fs::path& dir, ThermalFrameData* frame);
static void ReadLabels(const fs::path& dir, ThermalFrameData* frame);

std::string ThermalFrameData::Environment() const {
  return scenario.find("office") != std::string::npos ? "office" : "tunnel";
}

std::string ThermalFrameData::World() const {
  return world_seed < 0 ? scenario : scenario + "#" + std::to_string(world_seed);
}

void AssignWorldSeeds(const std::string& dataset_dir, std::vector<ThermalFrameData>* frames) {
  const fs::path manifest_path = fs::path(dataset_dir) / "manifest.json";
  if (!fs::exists(manifest_path)) return;
  std::map<std::string, int64_t> seeds;  // frame folder name -> world seed
  try {
    for (const FrameRecord& r : ManifestFrames(ReadManifest(dataset_dir))) {
      seeds[fs::path(FrameDirName(r.index)).filename().string()] =
          static_cast<int64_t>(r.world_seed);
    }
  } catch (const nlohmann::json::exception& e) {
    throw core::Error(manifest_path.string() + ": malformed manifest: " + e.what());
  }
  for (ThermalFrameData& f : *frames) {
    const std::string name = fs::path(f.dir).filename().string();
    const auto it = seeds.find(name);
    if (it == seeds.end()) {
      throw core::Error(manifest_path.string() + ": does not list frame " + f.dir +
                        " (no frames[].world_seed for it)");
    }
    f.world_seed = it->second;
  }
}

std::vector<std::string> ListThermalFrames(const std::string& dataset_dir) {
  const fs::path root(dataset_dir);
  if (!fs::is_directory(root)) throw core::Error(dataset_dir + ": dataset folder not found");
  std::vector<std::string> dirs;
  if (fs::is_directory(root / "frames")) {
    for (const auto& entry : fs::directory_iterator(root / "frames")) {
      if (entry.is_directory() && fs::exists(entry.path() / "labels.json")) {
        dirs.push_back(entry.path().string());
      }
    }
  } else if (fs::exists(root / "labels.json")) {
    dirs.push_back(root.string());
  }
  std::sort(dirs.begin(), dirs.end());
  if (dirs.empty()) {
    throw core::Error(dataset_dir + ": no frames (expected frames/NNNNNN/labels.json)");
  }
  std::vector<std::string> thermal;
  std::string sensor;
  bool relative = false;
  for (const std::string& d : dirs) {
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
  f.dir = frame_dir;
  const fs::path dir(frame_dir);
  if (!FindThermal(dir, &f.sensor, &f.relative)) {
    throw core::Error(frame_dir + ": no thermal image (<sensor>_cK.png or _counts.png)");
  }
  if (images) ReadImages(dir, &f);
  ReadLabels(dir, &f);
  return f;
}

static void ReadImages(const fs::path& dir, ThermalFrameData* frame) {
  ThermalFrameData& f = *frame;
  // Image: centi-Kelvin (0 = invalid) to C, or counts.
  const cv::Mat raw = ReadPng16(dir / (f.sensor + (f.relative ? "_counts.png" : "_cK.png")));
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
  f.instance = ReadPng16(dir / "gt" / (f.sensor + "_instance.png"));
  if (f.instance.size() != f.image.size()) {
    throw core::Error((dir / "gt" / (f.sensor + "_instance.png")).string() +
                      ": size differs from the thermal image");
  }
}

static void ReadLabels(const fs::path& dir, ThermalFrameData* frame) {
  ThermalFrameData& f = *frame;
  // labels.json: frame index, scenario, people in the thermal camera.
  const fs::path labels_path = dir / "labels.json";
  std::ifstream in(labels_path);
  nlohmann::json labels;
  try {
    in >> labels;
    f.frame_index = labels.at("frame").get<int>();
    f.scenario = labels.at("scenario").get<std::string>();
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
    throw core::Error(labels_path.string() + ": " + e.what());
  }
}

std::vector<Split> SplitFrames(const std::vector<ThermalFrameData>& frames) {
  using WorldKey = std::pair<std::string, int64_t>;  // scenario name, world seed (-1: none)
  std::vector<WorldKey> worlds;
  for (const ThermalFrameData& f : frames) worlds.emplace_back(f.scenario, f.world_seed);
  std::sort(worlds.begin(), worlds.end());
  worlds.erase(std::unique(worlds.begin(), worlds.end()), worlds.end());
  // Frames of one world are strongly correlated (same walls, same people a moment later), so
  // test and, where there are enough worlds, validation frames come from worlds of their own.
  const std::size_t n = worlds.size();
  std::map<WorldKey, int> world_split;  // -1: by frame seed
  for (std::size_t i = 0; i < n; ++i) {
    int s = -1;
    if (n >= 4) {
      s = i % 4 == 1 ? static_cast<int>(Split::kTest)
                     : (i % 4 == 3 ? static_cast<int>(Split::kValidation)
                                   : static_cast<int>(Split::kTrain));
    } else if (n >= 2 && i % 3 == 1) {
      s = static_cast<int>(Split::kTest);
    }
    world_split[worlds[i]] = s;
  }
  std::vector<Split> split;
  for (const ThermalFrameData& f : frames) {
    const uint64_t h = core::HashKey({static_cast<uint64_t>(f.frame_index), 0x73706c6974ull});
    const int s = world_split[{f.scenario, f.world_seed}];
    if (s >= 0 && (n >= 4 || s == static_cast<int>(Split::kTest))) {
      split.push_back(static_cast<Split>(s));
    } else if (n == 1 && h % 5 == 1) {
      split.push_back(Split::kTest);
    } else {
      split.push_back(h % 4 == 0 ? Split::kValidation : Split::kTrain);
    }
  }
  return split;
}

const char* SplitName(Split split) {
  switch (split) {
    case Split::kTrain:
      return "train";
    case Split::kValidation:
      return "validation";
    case Split::kTest:
      return "test";
  }
  return "?";
}

}  // namespace tofir::eval
