#include "eval/sweep/sweep_folder.h"

#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/folders.h"

namespace tofir::eval {
namespace {

namespace fs = std::filesystem;

}  // namespace

SweepFolder::SweepFolder(std::string dir, int64_t run_count) : dir_(std::move(dir)) {
  for (int64_t n = run_count - 1; n >= 100000; n /= 10) ++digits_;
}

std::string SweepFolder::File(const std::string& name) const {
  return (fs::path(dir_) / name).string();
}

std::string SweepFolder::RunDir(int64_t index) const {
  char name[32];
  std::snprintf(name, sizeof name, "%0*lld", digits_, static_cast<long long>(index));
  return (fs::path(dir_) / "runs" / name).string();
}

std::string SweepFolder::CopyFile(int64_t index) const { return RunDir(index) + ".yaml"; }
std::string SweepFolder::LogFile(int64_t index) const { return RunDir(index) + ".log"; }

void SweepFolder::Prepare(const SweepManifest& manifest, const std::string& scenario_text,
                          bool resume) const {
  const core::Location where{dir_, 0, 0};
  std::error_code ec;
  const bool fresh = !fs::exists(dir_, ec) || io::IsEmptyFolder(dir_);
  if (!fresh) {
    if (!fs::is_directory(dir_, ec)) throw core::Error(where, "--out exists and is not a folder");
    if (!resume) {
      throw core::Error(where,
                        "--out is not empty: pass --resume to continue the sweep there, or "
                        "choose a new folder");
    }
    const SweepManifest there = ReadSweepManifest(dir_);
    const std::string difference = there.DifferenceFrom(manifest);
    if (!difference.empty()) {
      throw core::Error(where, "holds another sweep (" + difference +
                                   " differ): --resume "
                                   "continues only the same sweep");
    }
    if (there.Shard() != manifest.Shard()) {
      throw core::Error(where, "holds shard " + there.Shard() + ", not " + manifest.Shard());
    }
  }
  fs::create_directories(dir_, ec);
  if (ec) throw core::Error(where, "cannot create folder: " + ec.message());
  io::WriteFileAtomic(File("sweep.json"), manifest.ToJson().dump(2) + "\n");
  io::WriteFileAtomic(File("scenario.yaml"), scenario_text);
}

bool SweepFolder::RunComplete(int64_t index, const std::string& copy_text) const {
  std::error_code ec;
  if (!fs::exists(CopyFile(index), ec) || io::ReadFileText(CopyFile(index)) != copy_text) {
    return false;
  }
  std::string why;
  return ReadEvents(index, &why).has_value();
}

void SweepFolder::WriteCopy(int64_t index, const std::string& copy_text) const {
  std::error_code ec;
  const fs::path events = fs::path(RunDir(index)) / "events.json";
  fs::remove(events, ec);
  if (ec)
    throw core::Error(core::Location{events.string(), 0, 0}, "cannot remove: " + ec.message());
  io::AtomicWriteOptions options;
  options.create_folders = true;  // runs/
  io::WriteBytesAtomic(CopyFile(index), {copy_text}, options);
}

std::optional<nlohmann::json> SweepFolder::ReadEvents(int64_t index, std::string* why) const {
  const std::string file = (fs::path(RunDir(index)) / "events.json").string();
  std::error_code ec;
  if (!fs::exists(file, ec)) {
    *why = "no " + file;
    return std::nullopt;
  }
  nlohmann::json events = nlohmann::json::parse(io::ReadFileText(file), nullptr, false);
  if (events.is_discarded() || !events.is_object() || !events.contains("collisions")) {
    *why = file + " is not a run's events";
    return std::nullopt;
  }
  return events;
}

}  // namespace tofir::eval
