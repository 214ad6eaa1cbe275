#include "eval/studies/dataset_frames.h"

#include <algorithm>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/rng.h"
#include "eval/dataset/dataset_manifest.h"
#include "io/atomic_file.h"
#include "io/png_read.h"

namespace tofir::eval {
namespace fs = std::filesystem;

std::string DatasetFrame::World() const {
  return world_seed < 0 ? scenario : scenario + "#" + std::to_string(world_seed);
}

std::vector<std::string> ListFrameDirs(const std::string& dataset_dir) {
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
  return dirs;
}

DatasetFrame ReadDatasetFrame(const std::string& frame_dir, nlohmann::json* labels) {
  const fs::path labels_path = fs::path(frame_dir) / "labels.json";
  const std::string text = io::ReadFileText(labels_path.string());
  nlohmann::json parsed;
  DatasetFrame f;
  f.dir = frame_dir;
  try {
    parsed = nlohmann::json::parse(text);
    f.frame_index = parsed.at("frame").get<int>();
    f.scenario = parsed.at("scenario").get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    throw core::Error(labels_path.string() + ": " + e.what());
  }
  if (labels != nullptr) *labels = std::move(parsed);
  return f;
}

cv::Mat ReadFramePng16(const std::string& path) { return io::ReadGreyPng(path, 16); }

void AssignWorldSeeds(const std::string& dataset_dir, std::vector<DatasetFrame>* frames) {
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
  for (DatasetFrame& f : *frames) {
    const std::string name = fs::path(f.dir).filename().string();
    const auto it = seeds.find(name);
    if (it == seeds.end()) {
      throw core::Error(manifest_path.string() + ": does not list frame " + f.dir +
                        " (no frames[].world_seed for it)");
    }
    f.world_seed = it->second;
  }
}

std::vector<Split> SplitFrames(const std::vector<DatasetFrame>& frames) {
  using WorldKey = std::pair<std::string, int64_t>;  // scenario name, world seed (-1: none)
  std::vector<WorldKey> worlds;
  for (const DatasetFrame& f : frames) worlds.emplace_back(f.scenario, f.world_seed);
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
  for (const DatasetFrame& f : frames) {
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

void ReadDatasetSplit(const std::vector<std::string>& data_dirs, const FrameLister& list_frames,
                      std::vector<std::string>* dirs, std::vector<Split>* split,
                      std::vector<std::string>* worlds) {
  if (data_dirs.empty()) throw core::Error("no dataset folder given");
  dirs->clear();
  std::vector<DatasetFrame> keys;
  for (const std::string& data_dir : data_dirs) {
    std::vector<DatasetFrame> k;
    for (const std::string& d : list_frames(data_dir)) {
      dirs->push_back(d);
      k.push_back(ReadDatasetFrame(d));
    }
    AssignWorldSeeds(data_dir, &k);
    keys.insert(keys.end(), k.begin(), k.end());
  }
  *split = SplitFrames(keys);
  if (worlds != nullptr) {
    worlds->clear();
    for (const DatasetFrame& k : keys) worlds->push_back(k.World());
  }
}

}  // namespace tofir::eval
