#include "eval/dataset/dataset_manifest.h"

#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/sha256.h"

namespace tofir::eval {

namespace fs = std::filesystem;

nlohmann::json FrameRecord::ToJson() const {
  nlohmann::json j;
  j["index"] = index;
  j["dir"] = FrameDirName(index);
  j["time_s"] = time_s;
  j["world_seed"] = world_seed;
  if (!conditions.is_null()) j["conditions"] = conditions;
  nlohmann::json f = nlohmann::json::object();
  for (const auto& [path, e] : files) f[path] = {{"sha256", e.sha256}, {"bytes", e.bytes}};
  j["files"] = f;
  return j;
}

FrameRecord FrameRecord::FromJson(const nlohmann::json& j) {
  FrameRecord r;
  r.index = j.at("index").get<int64_t>();
  r.time_s = j.at("time_s").get<double>();
  r.world_seed = j.at("world_seed").get<uint64_t>();
  if (j.contains("conditions")) r.conditions = j.at("conditions");
  for (const auto& [path, e] : j.at("files").items()) {
    r.files[path] = {e.at("sha256").get<std::string>(), e.at("bytes").get<uint64_t>()};
  }
  return r;
}

nlohmann::json DatasetHeader::ToJson() const {
  nlohmann::json j;
  j["format"] = "tofir-dataset/1";
  j["tofir_version"] = tofir_version;
  j["scenario"] = scenario;
  j["spec"] = spec;
  j["seed"] = seed;
  j["frames_total"] = frames_total;
  j["sensors"] = sensors;
  if (shard_count > 1) j["shard"] = {{"index", shard_index}, {"count", shard_count}};
  if (quality != "standard") j["quality"] = quality;
  return j;
}

DatasetHeader DatasetHeader::FromJson(const nlohmann::json& j) {
  DatasetHeader h;
  h.tofir_version = j.at("tofir_version").get<std::string>();
  h.scenario = j.at("scenario");
  h.spec = j.at("spec");
  h.seed = j.at("seed").get<uint64_t>();
  h.frames_total = j.at("frames_total").get<int64_t>();
  h.sensors = j.at("sensors").get<std::vector<std::string>>();
  if (j.contains("shard")) {
    h.shard_index = j.at("shard").at("index").get<int>();
    h.shard_count = j.at("shard").at("count").get<int>();
  }
  if (j.contains("quality")) h.quality = j.at("quality").get<std::string>();
  return h;
}

std::vector<int64_t> DatasetHeader::ShardFrames() const {
  std::vector<int64_t> frames;
  for (int64_t k = shard_index; k < frames_total; k += shard_count) frames.push_back(k);
  return frames;
}

std::string FrameName(int64_t index) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06lld", static_cast<long long>(index));
  return name;
}

std::string FrameDirName(int64_t index) { return "frames/" + FrameName(index); }

FileTable HashFolder(const std::string& dir) {
  FileTable table;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (!it->is_regular_file(ec)) continue;
    FileEntry e;
    e.sha256 = io::Sha256File(it->path().string(), &e.bytes);
    table[fs::relative(it->path(), dir).generic_string()] = e;
  }
  if (ec) throw core::Error(core::Location{dir, 0, 0}, "cannot list folder: " + ec.message());
  return table;
}

bool FolderMatches(const std::string& dir, const FileTable& files) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return false;
  try {
    const FileTable present = HashFolder(dir);
    if (present.size() != files.size()) return false;
    for (const auto& [path, e] : files) {
      const auto it = present.find(path);
      if (it == present.end() || it->second.sha256 != e.sha256 || it->second.bytes != e.bytes) {
        return false;
      }
    }
    return true;
  } catch (const core::Error&) {
    return false;
  }
}

nlohmann::json MakeManifest(const DatasetHeader& header, const std::vector<FrameRecord>& frames,
                            const FileTable& top_files) {
  nlohmann::json m = header.ToJson();
  nlohmann::json list = nlohmann::json::array();
  for (const FrameRecord& r : frames) list.push_back(r.ToJson());
  m["frames"] = list;
  nlohmann::json files = nlohmann::json::object();
  for (const auto& [path, e] : top_files) files[path] = {{"sha256", e.sha256}, {"bytes", e.bytes}};
  m["files"] = files;
  return m;
}

nlohmann::json ReadManifest(const std::string& dir) {
  const std::string path = (fs::path(dir) / "manifest.json").string();
  const std::string text = io::ReadFileText(path);  // a regular file within the read-back limit
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw core::Error(core::Location{path, 0, 0}, std::string("malformed manifest: ") + e.what());
  }
}

std::vector<FrameRecord> ManifestFrames(const nlohmann::json& manifest) {
  std::vector<FrameRecord> frames;
  for (const nlohmann::json& f : manifest.at("frames")) frames.push_back(FrameRecord::FromJson(f));
  return frames;
}

}  // namespace tofir::eval
