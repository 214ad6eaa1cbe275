#include "eval/dataset/dataset_writer.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/limits.h"
#include "core/message_text.h"
#include "core/paths.h"
#include "core/progress.h"
#include "eval/dataset/calibration_file.h"
#include "eval/dataset/coco_export.h"
#include "eval/dataset/dataset_manifest.h"
#include "eval/dataset/dataset_spec.h"
#include "eval/run/scenario_session.h"
#include "io/atomic_file.h"
#include "io/folders.h"
#include "io/png_io.h"
#include "io/sha256.h"
#include "io/write_times.h"
#include "sensor_models/rig/rig.h"

namespace tofir::eval {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

core::Error FolderError(const fs::path& dir, const std::string& message) {
  return core::Error(core::Location{dir.string(), 0, 0}, message);
}

nlohmann::json ParseJsonFile(const fs::path& path) {
  try {
    return nlohmann::json::parse(io::ReadFileText(path.string()));
  } catch (const nlohmann::json::exception& e) {
    throw FolderError(path, std::string("malformed JSON: ") + e.what());
  }
}

// Names a killed run leaves behind: staging folders ("NNNNNN.partial<suffix>") and temporary
// files ("<name>.tmp<suffix>"), the suffix from io::UniqueNameSuffix() (digits, a-f, '-'; older
// versions: the pid alone).
bool IsLeftover(const std::string& name) {
  for (const char* marker : {".partial", ".tmp"}) {
    const std::size_t at = name.rfind(marker);
    if (at == std::string::npos) continue;
    const std::string rest = name.substr(at + std::string(marker).size());
    if (!rest.empty() && std::all_of(rest.begin(), rest.end(), [](char c) {
          return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || c == '-';
        })) {
      return true;
    }
  }
  return false;
}

void RemoveLeftovers(const fs::path& dir) {
  std::error_code ec;
  std::vector<fs::path> doomed;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (IsLeftover(it->path().filename().string())) {
      doomed.push_back(it->path());
      if (it->is_directory(ec)) it.disable_recursion_pending();
    }
  }
  for (const fs::path& p : doomed) fs::remove_all(p, ec);
}

// Empty but for the lock of the run that is starting (DIR/.tofir-run/lock and nothing else).
bool IsFreshFolder(const fs::path& dir) {
  std::error_code ec;
  if (io::IsEmptyFolder(dir.string())) return true;
  if (!fs::is_directory(dir, ec)) return false;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().filename() != ".tofir-run") return false;
  }
  for (fs::directory_iterator it(dir / ".tofir-run", ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().filename() != "lock") return false;
  }
  return !ec;
}

// An exclusive flock on DIR/.tofir-run/lock, held for the whole run so that two runs (on one host
// or, where the file system supports flock, several) never write one folder. Released by close.
class RunLock {
 public:
  explicit RunLock(const fs::path& out) {
    const fs::path run = out / ".tofir-run";
    const fs::path path = run / "lock";
    for (;;) {
      std::error_code ec;
      fs::create_directories(run, ec);
      if (ec || !fs::is_directory(run, ec)) {
        throw FolderError(run, "cannot create folder: " +
                                   (ec ? ec.message() : std::string("a file has that name")));
      }
      fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
      if (fd_ < 0) {
        const int open_errno = errno;
        throw FolderError(path,
                          std::string("cannot create lock file: ") + std::strerror(open_errno));
      }
      if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
        const int lock_errno = errno;
        ::close(fd_);
        fd_ = -1;
        if (lock_errno == EWOULDBLOCK) {
          throw core::Error(out.string() + " is being written by another tofir dataset run");
        }
        throw FolderError(path, std::string("cannot lock: ") + std::strerror(lock_errno));
      }
      // A run that finished removes .tofir-run (lock included) while holding the lock; if that
      // happened between our open and flock we hold a lock on a removed file: take a new one.
      struct stat held = {}, now = {};
      if (::fstat(fd_, &held) == 0 && ::stat(path.c_str(), &now) == 0 &&
          held.st_dev == now.st_dev && held.st_ino == now.st_ino) {
        return;
      }
      ::close(fd_);
      fd_ = -1;
    }
  }
  ~RunLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  int fd_ = -1;
};

// Creates `dir` (and parents); core::Error naming it when impossible.
void MakeFolder(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir, ec)) {
    throw FolderError(
        dir, "cannot create folder: " + (ec ? ec.message() : std::string("a file has that name")));
  }
}

FileEntry HashEntry(const fs::path& path) {
  FileEntry e;
  e.sha256 = io::Sha256File(path.string(), &e.bytes);
  return e;
}

// The COCO files and the manifest of a folder whose frames and calibration files (`calibration`,
// names relative to `out`) are in place.
void FinishDataset(const fs::path& out, const DatasetHeader& header,
                   const std::vector<FrameRecord>& records,
                   const std::vector<std::string>& calibration) {
  FileTable top;
  for (const std::string& name : calibration) top[name] = HashEntry(out / name);
  for (const std::string& sensor : header.sensors) {
    const std::string name = "coco_" + sensor + ".json";
    io::WriteFileAtomic(
        (out / name).string(),
        MakeCoco(out.string(), records, sensor, header.tofir_version).dump(1) + "\n");
    top[name] = HashEntry(out / name);
  }
  io::WriteFileAtomic((out / "manifest.json").string(),
                      MakeManifest(header, records, top).dump(2) + "\n");
}

// Sessions by world seed, the least recently used dropped beyond kMaxCachedWorlds.
class SessionCache {
 public:
  SessionCache(const DatasetSpec& spec, std::vector<std::string> sensors,
               sensors::RenderQuality quality)
      : spec_(spec), sensors_(std::move(sensors)), quality_(quality) {}

  ScenarioSession& Get(uint64_t world_seed, double* build_s) {
    ++clock_;
    for (Entry& e : entries_) {
      if (e.world_seed == world_seed) {
        e.last_used = clock_;
        return *e.session;
      }
    }
    if (entries_.size() >= static_cast<std::size_t>(kMaxCachedWorlds)) {
      entries_.erase(std::min_element(
          entries_.begin(), entries_.end(),
          [](const Entry& a, const Entry& b) { return a.last_used < b.last_used; }));
    }
    const Clock::time_point t = Clock::now();
    auto session = std::make_unique<ScenarioSession>(
        spec_.is_spec ? WorldVariant(spec_, world_seed) : spec_.base, quality_);
    session->SelectSensors(sensors_);
    *build_s += core::SecondsSince(t);
    entries_.push_back({world_seed, clock_, std::move(session)});
    return *entries_.back().session;
  }

 private:
  struct Entry {
    uint64_t world_seed;
    int64_t last_used;
    std::unique_ptr<ScenarioSession> session;
  };
  const DatasetSpec& spec_;
  std::vector<std::string> sensors_;
  sensors::RenderQuality quality_;
  std::vector<Entry> entries_;
  int64_t clock_ = 0;
};

std::string FileName(const std::string& path) { return fs::path(path).filename().string(); }

// The rig sensors `names` selects, in rig order (all when empty); the same check and error as
// ScenarioSession::SelectSensors, without building a world.
std::vector<std::string> SelectedSensors(const sensors::Rig& rig, const std::string& source,
                                         const std::vector<std::string>& names) {
  const std::vector<core::SensorCalibration>& all = rig.calibration().sensors;
  std::vector<bool> selected(all.size(), names.empty());
  for (const std::string& name : names) {
    const auto it = std::find_if(all.begin(), all.end(),
                                 [&](const core::SensorCalibration& s) { return s.name == name; });
    if (it == all.end()) {
      std::string known;
      for (const core::SensorCalibration& s : all) known += (known.empty() ? "" : ", ") + s.name;
      throw core::Error(core::Location{source, 0, 0},
                        "unknown sensor '" + name + "'; the rig has: " + known);
    }
    selected[it - all.begin()] = true;
  }
  std::vector<std::string> result;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (selected[i]) result.push_back(all[i].name);
  }
  return result;
}

DatasetHeader MakeHeader(const DatasetSpec& spec, const DatasetOptions& o,
                         std::vector<std::string> sensors) {
  DatasetHeader h;
  h.tofir_version = core::Version();
  if (spec.is_spec) {
    h.spec = {{"file", FileName(spec.source)}, {"sha256", io::Sha256Hex(spec.source_text)}};
    if (spec.base_file.empty()) {
      h.scenario = {{"name", spec.base.name}, {"file", nullptr}, {"sha256", nullptr}};
    } else {
      h.scenario = {{"name", spec.base.name},
                    {"file", FileName(spec.base_file)},
                    {"sha256", io::Sha256Hex(spec.base_text)}};
    }
  } else {
    h.spec = nullptr;
    h.scenario = {{"name", spec.base.name},
                  {"file", FileName(spec.source)},
                  {"sha256", io::Sha256Hex(spec.source_text)}};
  }
  h.seed = spec.seed;
  h.frames_total = o.frames;
  h.sensors = std::move(sensors);
  h.shard_index = o.shard_index;
  h.shard_count = o.shard_count;
  h.quality = sensors::RenderQualityName(o.quality);
  return h;
}

// The command that clears a dataset folder whose state cannot be trusted.
std::string RemoveFolderHint(const fs::path& out) {
  return "remove the folder (rm -r -- " + core::Quoted(out.string()) + ") and run again";
}

// The header of the dataset in `out` (from header_file), as DatasetHeader::ToJson writes it. One
// that cannot be read leaves no way to check the frames there: the folder is refused with the
// command that clears it.
nlohmann::json ReadHeaderOrRefuse(const fs::path& out, const fs::path& header_file) {
  try {
    return DatasetHeader::FromJson(ParseJsonFile(header_file)).ToJson();
  } catch (const nlohmann::json::exception& e) {
    throw FolderError(header_file, std::string("malformed dataset header: ") + e.what() + "; " +
                                       RemoveFolderHint(out));
  } catch (const core::Error& e) {
    throw core::Error(e.where(), e.message() + "; " + RemoveFolderHint(out));
  }
}

// The frame records of a killed run into `known`. A record that cannot be read (a garbage or
// truncated file) is removed: its frame is redone.
void ReadFrameRecords(const fs::path& records, std::map<int64_t, FrameRecord>* known) {
  std::error_code ec;
  std::vector<fs::path> broken;
  for (fs::directory_iterator it(records, ec), end; !ec && it != end; it.increment(ec)) {
    try {
      const FrameRecord r = FrameRecord::FromJson(ParseJsonFile(it->path()));
      (*known)[r.index] = r;
    } catch (const nlohmann::json::exception&) {
      broken.push_back(it->path());
    } catch (const core::Error&) {
      broken.push_back(it->path());
    }
  }
  for (const fs::path& p : broken) fs::remove_all(p, ec);
}

// Makes `out` ready for a run and returns the records of frames already there (resume).
// `out_existed`: whether `out` existed before the run's lock was taken (it is created for it).
std::map<int64_t, FrameRecord> PrepareOutput(const fs::path& out, const DatasetHeader& header,
                                             bool resume, bool out_existed) {
  std::map<int64_t, FrameRecord> known;
  std::error_code ec;
  const fs::path run = out / ".tofir-run";
  const bool fresh = !out_existed || IsFreshFolder(out);
  if (!fresh) {
    if (!resume) {
      throw FolderError(out,
                        "is not empty; pass --resume to complete the dataset in it, or "
                        "choose a new folder");
    }
    // The dataset there must be this one: same scenario or spec, seed, frames, sensors, shard.
    fs::path header_file = run / "header.json";
    if (!fs::exists(header_file, ec)) header_file = out / "manifest.json";
    if (!fs::exists(header_file, ec)) {
      throw FolderError(out,
                        "holds no tofir dataset to resume (no manifest.json or "
                        ".tofir-run/header.json)");
    }
    const nlohmann::json existing_header = ReadHeaderOrRefuse(out, header_file);
    if (existing_header != header.ToJson()) {
      throw FolderError(out,
                        "holds a dataset of another scenario, spec, seed, frame count, "
                        "sensor list, shard, render quality or tofir version (see " +
                            header_file.filename().string() +
                            "); resume it with the same "
                            "arguments or choose a new folder");
    }
    RemoveLeftovers(out);
    try {
      if (fs::exists(out / "manifest.json", ec)) {
        for (const FrameRecord& r : ManifestFrames(ParseJsonFile(out / "manifest.json"))) {
          known[r.index] = r;
        }
      }
    } catch (const nlohmann::json::exception& e) {
      throw FolderError(out / "manifest.json", std::string("malformed frame list: ") + e.what() +
                                                   "; " + RemoveFolderHint(out));
    }
    ReadFrameRecords(run / "records", &known);
  }
  // header.json first, so that a folder with anything of ours in it is one --resume accepts; and
  // a fresh folder gets back to empty (or absent) when this fails, so that a plain rerun works.
  try {
    MakeFolder(run);
    io::WriteFileAtomic((run / "header.json").string(), header.ToJson().dump(2) + "\n");
    MakeFolder(run / "records");
    MakeFolder(out / "frames");
  } catch (...) {
    if (fresh) {
      fs::remove_all(run, ec);
      fs::remove(out / "frames", ec);  // empty: only ever created here
      if (!out_existed) fs::remove(out, ec);
    }
    throw;
  }
  return known;
}

// The regular files below `dir`, relative to it ('/' separated).
std::set<std::string> FileNames(const fs::path& dir) {
  std::set<std::string> names;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->is_regular_file(ec)) names.insert(fs::relative(it->path(), dir).generic_string());
  }
  return names;
}

std::set<std::string> ListedNames(const FileTable& files) {
  std::set<std::string> names;
  for (const auto& [path, e] : files) names.insert(path);
  return names;
}

fs::path RecordPath(const fs::path& out, int64_t index) {
  return out / ".tofir-run" / "records" /
         (fs::path(FrameDirName(index)).filename().string() + ".json");
}

}  // namespace

nlohmann::json DatasetSummary::ToJson() const {
  const double per_frame = frames_written > 0 ? 1.0 / static_cast<double>(frames_written) : 0.0;
  const auto per_sensor = [&](const std::map<std::string, double>& seconds_by_sensor) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [sensor, s] : seconds_by_sensor) j[sensor] = s * per_frame;
    return j;
  };
  return {{"out", out},
          {"frames_written", frames_written},
          {"frames_skipped", frames_skipped},
          {"seconds", seconds},
          {"frames_per_s", frames_written > 0 && seconds > 0 ? frames_written / seconds : 0.0},
          {"bytes_per_frame", static_cast<double>(frame_bytes) * per_frame},
          {"seconds_per_frame",
           {{"build_worlds", build_s * per_frame},
            {"frame", frames_s * per_frame},
            {"ground_truth", per_sensor(ground_truth_s)},
            {"render", per_sensor(render_s)},
            {"labels", labels_s * per_frame},
            {"files", files_s * per_frame},
            {"record", record_s * per_frame},
            {"finish", finish_s * per_frame}}},
          {"cpu_seconds_per_frame",
           {{"png_encode", cpu_encode_s * per_frame},
            {"sha256", cpu_hash_s * per_frame},
            {"file_write", cpu_write_s * per_frame}}}};
}

namespace {

void CheckFrameOptions(const DatasetOptions& o) {
  if (o.frames <= 0) throw core::Error("--frames must be at least 1");
  if (o.shard_count < 1 || o.shard_index < 0 || o.shard_index >= o.shard_count) {
    throw core::Error("--shard i/N needs 0 <= i < N");
  }
}

// A plain scenario must last long enough for the frames asked for.
void CheckDuration(const DatasetSpec& spec, int64_t frame_count, double rate_hz) {
  if (spec.is_spec) return;
  const double last_s = static_cast<double>(frame_count - 1) / rate_hz;
  if (last_s > spec.base.duration_s + 1e-9) {
    std::ostringstream m;
    m << frame_count << " frames at " << rate_hz << " Hz reach t = " << last_s
      << " s, beyond the scenario's duration_s of " << spec.base.duration_s
      << " s (use fewer frames or a longer scenario)";
    throw core::Error(core::Location{spec.source, 0, 0}, m.str());
  }
}

// The sensor pixels the whole dataset writes (frames x pixels of the selected sensors) within
// core::kMaxOutputPixels; core::Error naming the scenario or spec otherwise.
void CheckOutputPixels(const DatasetSpec& spec, const sensors::Rig& rig,
                       const std::vector<std::string>& sensor_names, int64_t frame_count) {
  double pixels_per_frame = 0;
  for (const core::SensorCalibration& s : rig.calibration().sensors) {
    if (std::find(sensor_names.begin(), sensor_names.end(), s.name) == sensor_names.end()) continue;
    pixels_per_frame += static_cast<double>(s.intrinsics.width) * s.intrinsics.height;
  }
  const double pixels = pixels_per_frame * static_cast<double>(frame_count);
  if (pixels > static_cast<double>(core::kMaxOutputPixels)) {
    std::ostringstream m;
    m << frame_count << " frames of " << pixels_per_frame << " sensor pixels write " << pixels
      << " pixels, more than the limit of " << core::kMaxOutputPixels
      << " (docs/scenario.md \"Limits\"): use fewer --frames or --sensors";
    throw core::Error(core::Location{spec.source, 0, 0}, m.str());
  }
}

// The shard's frames, drawn up front and rendered grouped by world seed (groups in the order of
// their first frame, frames in index order within one): each world is built once, and only
// the worlds the shard uses are. Frames are independent, so the bytes do not depend on the
// order they are rendered in. Returns (world seed, frame) in render order.
std::vector<std::pair<uint64_t, int64_t>> RenderOrder(const DatasetSpec& spec,
                                                      const std::vector<int64_t>& frames,
                                                      double rate_hz) {
  std::vector<std::pair<uint64_t, int64_t>> order;
  std::map<uint64_t, std::size_t> group;  // world seed -> rank of its first frame
  for (const int64_t k : frames) {
    const uint64_t seed = DrawFrame(spec, k, rate_hz).world_seed;
    group.emplace(seed, group.size());
    order.emplace_back(seed, k);
  }
  std::stable_sort(order.begin(), order.end(), [&](const auto& a, const auto& b) {
    return group.at(a.first) < group.at(b.first);
  });
  for (const auto& [seed, rank] : group) CheckWorldVariant(spec, seed);
  return order;
}

// Whether the output folder exists; throws when it is something else than a folder.
bool OutputFolderExists(const fs::path& out) {
  std::error_code exists_ec;
  const bool out_existed = fs::exists(out, exists_ec);
  if (out_existed && !fs::is_directory(out, exists_ec)) {
    throw FolderError(out, "exists and is not a folder");
  }
  return out_existed;
}

// Frames already complete (resume): a record and a folder that matches it.
std::set<int64_t> CompleteFrames(const fs::path& out, const std::vector<int64_t>& frames,
                                 const std::map<int64_t, FrameRecord>& known) {
  std::set<int64_t> complete;
  for (const int64_t k : frames) {
    const auto it = known.find(k);
    if (it != known.end() && FolderMatches((out / FrameDirName(k)).string(), it->second.files)) {
      complete.insert(k);
    }
  }
  return complete;
}

// The stage times of one frame, into the summary (per sensor for the selected sensors).
void AddFrameStats(const sensors::Rig& rig, const ScenarioSession& session, const FrameStats& stats,
                   DatasetSummary* summary) {
  const std::vector<core::SensorCalibration>& rig_sensors = rig.calibration().sensors;
  for (std::size_t i = 0; i < rig_sensors.size(); ++i) {
    if (!session.IsSelected(static_cast<int>(i))) continue;
    summary->ground_truth_s[rig_sensors[i].name] += stats.ground_truth_s[i];
    summary->render_s[rig_sensors[i].name] += stats.sensor_s[i];
  }
  summary->labels_s += stats.labels_s;
  summary->files_s += stats.files_s;
}

// The record of a frame just written holds the checksums taken while writing (the files are not
// read back); the folder must hold those files and no others. Written to .tofir-run/records.
FrameRecord WriteRecord(const fs::path& out, int64_t k, const FrameDraw& draw,
                        const FrameStats& stats) {
  const fs::path dir = out / FrameDirName(k);
  FrameRecord record;
  record.index = k;
  record.time_s = draw.time_s;
  record.world_seed = draw.world_seed;
  record.conditions = stats.conditions;
  for (const io::WrittenFile& f : stats.files) record.files[f.path] = {f.sha256, f.bytes};
  TOFIR_CHECK(FileNames(dir) == ListedNames(record.files));
  try {
    io::WriteFileAtomic(RecordPath(out, k).string(), record.ToJson().dump(1) + "\n");
  } catch (...) {
    std::error_code ec;
    fs::remove_all(dir, ec);  // a frame without its record would only be redone
    throw;
  }
  return record;
}

// Renders frame k of world `world_seed` into its folder (replacing what a killed run left) and
// writes its record.
FrameRecord WriteDatasetFrame(const DatasetSpec& spec, const sensors::Rig& rig,
                              const DatasetOptions& o, const fs::path& out, uint64_t world_seed,
                              int64_t k, double rate_hz, SessionCache* cache,
                              DatasetSummary* summary) {
  const fs::path dir = out / FrameDirName(k);
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::remove(RecordPath(out, k), ec);

  const FrameDraw draw = DrawFrame(spec, k, rate_hz);
  TOFIR_CHECK(draw.world_seed == world_seed);
  ScenarioSession& session = cache->Get(draw.world_seed, &summary->build_s);
  if (spec.is_spec) session.ReplaceDynamic(draw.scenario);
  Clock::time_point t = Clock::now();
  FrameStats stats;
  session.WriteFrame(draw.time_s, static_cast<int>(k), dir.string(), o.threads, nullptr, &stats);
  summary->frames_s += core::SecondsSince(t);
  AddFrameStats(rig, session, stats, summary);

  t = Clock::now();
  FrameRecord record = WriteRecord(out, k, draw, stats);
  summary->record_s += core::SecondsSince(t);
  for (const auto& [path, e] : record.files) summary->frame_bytes += e.bytes;
  return record;
}

}  // namespace

DatasetSummary WriteDataset(const DatasetOptions& o) {
  const Clock::time_point start = Clock::now();
  DatasetSummary summary;
  summary.out = o.out;
  CheckFrameOptions(o);

  // Everything that can be wrong with the input fails here, before the output folder is touched.
  const DatasetSpec spec = LoadDatasetSpec(o.source);
  // The rig (and calibration.yaml) of the first world seed, as before; the rig does not depend
  // on the world built, so none is built for it.
  const core::Scenario rig_scenario =
      spec.is_spec ? WorldVariant(spec, spec.world_seeds.front()) : spec.base;
  const sensors::Rig rig(rig_scenario);
  const std::vector<std::string> sensor_names =
      SelectedSensors(rig, rig_scenario.source, o.sensors);
  const double rate_hz = rig.calibration().sensors.front().rate_hz;
  CheckDuration(spec, o.frames, rate_hz);
  CheckOutputPixels(spec, rig, sensor_names, o.frames);
  const DatasetHeader header = MakeHeader(spec, o, sensor_names);
  const std::vector<int64_t> frames = header.ShardFrames();
  const std::vector<std::pair<uint64_t, int64_t>> order = RenderOrder(spec, frames, rate_hz);

  // The output folder, locked; what a previous run left is checked against the header.
  const fs::path out(o.out);
  const bool out_existed = OutputFolderExists(out);
  // Held until the run ends (its .tofir-run, lock included, is removed while it is held). A folder
  // holding nothing but .tofir-run/lock still counts as fresh (IsFreshFolder).
  const RunLock lock(out);
  std::map<int64_t, FrameRecord> known = PrepareOutput(out, header, o.resume, out_existed);
  const std::vector<std::string> calibration_files = WriteCalibrationFiles(
      out.string(), rig.calibration(),
      core::BelievedCalibration(rig.calibration(), rig_scenario.calibration_error));

  // The frames in render order. Frames already complete (resume) are kept, not rendered;
  // progress and its rate count only the frames rendered now.
  SessionCache cache(spec, o.sensors, o.quality);
  std::map<int64_t, FrameRecord> written;  // by frame index
  const io::WriteTimes before = io::CumulativeWriteTimes();
  {
    const std::set<int64_t> complete = CompleteFrames(out, frames, known);
    core::Progress progress("dataset", static_cast<int64_t>(frames.size() - complete.size()),
                            "frames", o.progress);
    for (const auto& [world_seed, k] : order) {
      if (complete.count(k)) {
        written.emplace(k, known.at(k));
        ++summary.frames_skipped;
        continue;
      }
      written.emplace(
          k, WriteDatasetFrame(spec, rig, o, out, world_seed, k, rate_hz, &cache, &summary));
      ++summary.frames_written;
      progress.Advance();
    }
  }
  std::vector<FrameRecord> records;  // in frame order
  for (auto& [k, r] : written) records.push_back(std::move(r));
  const io::WriteTimes after = io::CumulativeWriteTimes();
  summary.cpu_encode_s = after.encode_s - before.encode_s;
  summary.cpu_hash_s = after.hash_s - before.hash_s;
  summary.cpu_write_s = after.write_s - before.write_s;

  // COCO files and the manifest; the run's own folder goes.
  const Clock::time_point t = Clock::now();
  FinishDataset(out, header, records, calibration_files);
  std::error_code ec;
  fs::remove_all(out / ".tofir-run", ec);
  summary.finish_s = core::SecondsSince(t);
  summary.seconds = core::SecondsSince(start);
  return summary;
}

namespace {

// A finished shard of a dataset, as its manifest describes it.
struct Shard {
  fs::path dir;
  DatasetHeader header;
  std::vector<FrameRecord> frames;
  std::string calibration_sha256;
  FileTable calibration_files;  // the dataset-level files but the COCO files
};

bool IsCocoFile(const std::string& name) { return name.rfind("coco_", 0) == 0; }

Shard ReadShard(const std::string& s) {
  Shard part;
  part.dir = s;
  const nlohmann::json manifest = ReadManifest(s);
  try {
    part.header = DatasetHeader::FromJson(manifest);
    part.frames = ManifestFrames(manifest);
    part.calibration_sha256 = manifest.at("files").at("calibration.yaml").at("sha256");
    for (const auto& [name, entry] : manifest.at("files").items()) {
      if (!IsCocoFile(name)) part.calibration_files[name] = {entry.at("sha256"), entry.at("bytes")};
    }
  } catch (const nlohmann::json::exception& e) {
    throw FolderError(fs::path(s) / "manifest.json",
                      std::string("malformed manifest: ") + e.what());
  }
  return part;
}

// Every shard must be a part of the same dataset, each frame in exactly one of them. Returns
// the shard and record of every frame, in frame order.
std::map<int64_t, std::pair<const Shard*, const FrameRecord*>> FramesOfShards(
    const std::vector<Shard>& parts, const DatasetHeader& merged) {
  std::map<int64_t, std::pair<const Shard*, const FrameRecord*>> frames;
  for (const Shard& part : parts) {
    DatasetHeader h = part.header;
    h.shard_index = 0;
    h.shard_count = 1;
    if (h.ToJson() != merged.ToJson() ||
        part.calibration_sha256 != parts.front().calibration_sha256) {
      throw FolderError(part.dir, "is a shard of another dataset than " +
                                      parts.front().dir.string() +
                                      " (scenario, spec, seed, frames, sensors, render quality, "
                                      "calibration or version differ)");
    }
    for (const FrameRecord& r : part.frames) {
      if (!frames.emplace(r.index, std::make_pair(&part, &r)).second) {
        throw FolderError(
            part.dir, "holds frame " + std::to_string(r.index) + ", which another shard holds too");
      }
    }
  }
  for (int64_t k = 0; k < merged.frames_total; ++k) {
    if (!frames.count(k)) {
      throw core::Error("frame " + std::to_string(k) + " of " +
                        std::to_string(merged.frames_total) +
                        " is in none of the shards given; merge needs every shard");
    }
  }
  return frames;
}

// Copies a frame folder and checks the copy against its shard's record (the merged dataset is
// staged as a whole: MergeDatasets).
void CopyFrame(const fs::path& from, const fs::path& to, const FrameRecord& record) {
  std::error_code ec;
  fs::copy(from, to, fs::copy_options::recursive, ec);
  if (ec) throw FolderError(from, "cannot copy frame: " + ec.message());
  if (!FolderMatches(to.string(), record.files)) {
    throw FolderError(from, "does not match the checksums in its shard's manifest");
  }
}

// Writes the merged dataset into `dir`: each frame copied and checked, then the calibration,
// COCO files and manifest.
void MergeInto(const fs::path& dir, const std::vector<Shard>& parts, const DatasetHeader& merged,
               const std::map<int64_t, std::pair<const Shard*, const FrameRecord*>>& frames) {
  MakeFolder(dir / "frames");
  std::vector<FrameRecord> records;
  for (const auto& [k, source] : frames) {
    CopyFrame(source.first->dir / FrameDirName(k), dir / FrameDirName(k), *source.second);
    records.push_back(*source.second);
  }
  std::vector<std::string> calibration_files;
  for (const auto& [name, entry] : parts.front().calibration_files) {
    io::WriteFileAtomic((dir / name).string(), io::ReadFileText(parts.front().dir / name));
    if (HashEntry(dir / name).sha256 != entry.sha256) {
      throw FolderError(parts.front().dir / name, "does not match the checksum in its manifest");
    }
    calibration_files.push_back(name);
  }
  FinishDataset(dir, merged, records, calibration_files);
}

}  // namespace

void MergeDatasets(const std::vector<std::string>& shards, const std::string& out_dir) {
  if (shards.empty()) throw core::Error("dataset merge needs at least one shard folder");
  const fs::path out(out_dir);
  std::error_code ec;
  if (fs::exists(out, ec) && !io::IsEmptyFolder(out.string())) {
    throw FolderError(out, "is not empty; merge into a new folder");
  }

  // Every shard must be a finished part of the same dataset.
  std::vector<Shard> parts;
  for (const std::string& s : shards) parts.push_back(ReadShard(s));
  DatasetHeader merged = parts.front().header;
  merged.shard_index = 0;
  merged.shard_count = 1;
  const auto frames = FramesOfShards(parts, merged);

  // The merged dataset is assembled in a staging sibling and renamed into place, so that a
  // failed merge (a checksum, a full disk) leaves nothing.
  if (out.has_parent_path()) MakeFolder(out.parent_path());
  const fs::path staging = io::StagingPathFor(out.string());
  try {
    MergeInto(staging, parts, merged, frames);
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
  io::CommitFolder(staging.string(), out.string());
}

}  // namespace tofir::eval
