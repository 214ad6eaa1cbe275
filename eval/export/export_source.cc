#include "eval/export/export_source.h"

#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "eval/dataset/dataset_manifest.h"
#include "io/atomic_file.h"

namespace tofir::eval {
namespace {

namespace fs = std::filesystem;

nlohmann::json ParseJson(const fs::path& path) {
  try {
    return nlohmann::json::parse(io::ReadFileText(path.string()));
  } catch (const nlohmann::json::exception& e) {
    throw core::Error(core::Location{path.string(), 0, 0},
                      std::string("malformed JSON: ") + e.what());
  }
}

ExportFrame Frame(const fs::path& dir, int64_t index, double time_s) {
  const fs::path frame_dir = dir / FrameDirName(index);
  if (!fs::is_directory(frame_dir)) {
    throw core::Error(core::Location{frame_dir.string(), 0, 0}, "frame folder missing");
  }
  return {index, frame_dir.string(), time_s, {}};
}

std::vector<ExportFrame> RunFrames(const fs::path& dir) {
  const fs::path path = dir / "timeline.json";
  std::vector<ExportFrame> frames;
  try {
    for (const nlohmann::json& f : ParseJson(path)) {
      ExportFrame frame = Frame(dir, f.at("frame").get<int64_t>(), f.at("time_s").get<double>());
      for (const nlohmann::json& e : f.at("exposures")) {
        frame.exposure_start_s[e.at("sensor").get<std::string>()] = e.at("start_s").get<double>();
      }
      frames.push_back(std::move(frame));
    }
  } catch (const nlohmann::json::exception& e) {
    throw core::Error(core::Location{path.string(), 0, 0},
                      std::string("not a tofir timeline: ") + e.what());
  }
  return frames;
}

std::vector<ExportFrame> DatasetFrames(const fs::path& dir) {
  std::vector<ExportFrame> frames;
  try {
    for (const FrameRecord& r : ManifestFrames(ReadManifest(dir.string()))) {
      frames.push_back(Frame(dir, r.index, r.time_s));
    }
  } catch (const nlohmann::json::exception& e) {
    throw core::Error(core::Location{(dir / "manifest.json").string(), 0, 0},
                      std::string("not a tofir dataset manifest: ") + e.what());
  }
  return frames;
}

}  // namespace

ExportSource ReadExportSource(const std::string& dir) {
  const fs::path root(dir);
  ExportSource source;
  source.dir = dir;
  if (fs::exists(root / "manifest.json")) {
    source.kind = ExportSource::Kind::kDataset;
    source.frames = DatasetFrames(root);
  } else if (fs::exists(root / "timeline.json")) {
    source.kind = ExportSource::Kind::kRun;
    source.frames = RunFrames(root);
  } else {
    throw core::Error(core::Location{dir, 0, 0},
                      "neither a tofir run (timeline.json) nor a tofir dataset (manifest.json)");
  }
  if (source.frames.empty()) {
    throw core::Error(core::Location{dir, 0, 0},
                      "no frames to export (a `tofir preview` folder has none)");
  }
  return source;
}

}  // namespace tofir::eval
