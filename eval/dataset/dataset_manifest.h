// The records of a dataset folder (docs/dataset.md "manifest.json"): what identifies a run (the
// header), one record per frame with the SHA-256 of each of its files, and the manifest that
// assembles them. During a run each finished frame's record is written atomically to
// DIR/.tofir-run/records/NNNNNN.json; the manifest is assembled from them at the end, so a killed
// run loses at most the frame it was writing.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tofir::eval {

struct FileEntry {
  std::string sha256;  // lower-case hex
  uint64_t bytes = 0;
};
// Relative path ('/' separated) -> checksum, sorted by path.
using FileTable = std::map<std::string, FileEntry>;

struct FrameRecord {
  int64_t index = 0;
  double time_s = 0;
  uint64_t world_seed = 0;
  nlohmann::json conditions;  // labels.json's "conditions" (frame_conditions.h); null: none
  FileTable files;            // relative to the frame folder

  nlohmann::json ToJson() const;
  static FrameRecord FromJson(const nlohmann::json& j);
};

// What identifies a run: runs with equal headers write byte-identical frames.
struct DatasetHeader {
  std::string tofir_version;
  nlohmann::json scenario;  // {"name", "file", "sha256"}
  nlohmann::json spec;      // {"file", "sha256"}, or null for a plain scenario
  uint64_t seed = 0;
  int64_t frames_total = 0;
  std::vector<std::string> sensors;
  int shard_index = 0, shard_count = 1;
  std::string quality = "standard";  // the render quality (sensors::RenderQualityName)

  // The JSON form; the shard appears only when shard_count > 1, the quality only when it is not
  // standard.
  nlohmann::json ToJson() const;
  static DatasetHeader FromJson(const nlohmann::json& j);
  // The frames this shard writes: i, i + N, i + 2N, ... below frames_total.
  std::vector<int64_t> ShardFrames() const;
};

// "000042": the six-digit name of a frame folder.
std::string FrameName(int64_t index);
// "frames/000042".
std::string FrameDirName(int64_t index);
// Checksums of every regular file below `dir` (paths relative to it). core::Error on read errors.
FileTable HashFolder(const std::string& dir);
// True when `dir` holds exactly the files of `files` with those checksums.
bool FolderMatches(const std::string& dir, const FileTable& files);

// manifest.json: the header, the frames (sorted by index) and the dataset-level files.
nlohmann::json MakeManifest(const DatasetHeader& header, const std::vector<FrameRecord>& frames,
                            const FileTable& top_files);
// Reads DIR/manifest.json; core::Error naming the file when it is missing or malformed.
nlohmann::json ReadManifest(const std::string& dir);
std::vector<FrameRecord> ManifestFrames(const nlohmann::json& manifest);

}  // namespace tofir::eval
