#include "eval/sweep/sweep_manifest.h"

#include <filesystem>

#include "core/error.h"
#include "core/paths.h"
#include "io/atomic_file.h"
#include "io/sha256.h"

namespace tofir::eval {

nlohmann::json SweepManifest::ToJson() const {
  return {{"format", "tofir-sweep"},
          {"version", 1},
          {"tofir_version", tofir_version},
          {"scenario", scenario},
          {"scenario_sha256", scenario_sha256},
          {"set", sets},
          {"draw", draws},
          {"draws", draw_count},
          {"seeds", seeds},
          {"detector", detector},
          {"runs", runs},
          {"shard", Shard()}};
}

SweepManifest SweepManifest::FromJson(const nlohmann::json& j, const std::string& file) {
  try {
    if (j.at("format").get<std::string>() != "tofir-sweep" || j.at("version").get<int>() != 1) {
      throw core::Error(core::Location{file, 0, 0}, "is not a tofir sweep manifest (version 1)");
    }
    SweepManifest m;
    m.tofir_version = j.at("tofir_version").get<std::string>();
    m.scenario = j.at("scenario").get<std::string>();
    m.scenario_sha256 = j.at("scenario_sha256").get<std::string>();
    m.sets = j.at("set").get<std::vector<std::string>>();
    m.draws = j.at("draw").get<std::vector<std::string>>();
    m.draw_count = j.at("draws").get<int>();
    m.seeds = j.at("seeds").get<std::vector<uint64_t>>();
    m.detector = j.at("detector").get<std::string>();
    m.runs = j.at("runs").get<int64_t>();
    const std::string shard = j.at("shard").get<std::string>();
    const std::size_t slash = shard.find('/');
    m.shard_index = std::stoi(shard.substr(0, slash));
    m.shard_count = std::stoi(shard.substr(slash + 1));
    return m;
  } catch (const nlohmann::json::exception& e) {
    throw core::Error(core::Location{file, 0, 0},
                      std::string("is not a sweep manifest: ") + e.what());
  } catch (const std::logic_error&) {
    throw core::Error(core::Location{file, 0, 0}, "has a shard that is not i/N");
  }
}

std::string SweepManifest::DifferenceFrom(const SweepManifest& o) const {
  if (tofir_version != o.tofir_version) return "the tofir version";
  if (scenario_sha256 != o.scenario_sha256) return "the scenario (SHA-256)";
  if (sets != o.sets) return "the --set options";
  if (draws != o.draws || draw_count != o.draw_count) return "the --draw options";
  if (seeds != o.seeds) return "the seeds";
  if (detector != o.detector) return "the --detector";
  if (runs != o.runs) return "the run count";
  return "";
}

std::string SweepManifest::Shard() const {
  return std::to_string(shard_index) + "/" + std::to_string(shard_count);
}

SweepManifest ManifestOf(const SweepPlan& plan, const SweepPlanOptions& options, int shard_index,
                         int shard_count) {
  SweepManifest m;
  m.tofir_version = core::Version();
  m.scenario = plan.scenario_file();
  m.scenario_sha256 = io::Sha256Hex(plan.scenario_text());
  m.sets = options.sets;
  m.draws = options.draws;
  m.draw_count = options.draw_count;
  m.seeds = plan.seeds();
  m.detector = plan.detector();
  m.runs = plan.RunCount();
  m.shard_index = shard_index;
  m.shard_count = shard_count;
  return m;
}

SweepManifest ReadSweepManifest(const std::string& dir) {
  const std::string file = (std::filesystem::path(dir) / "sweep.json").string();
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) {
    throw core::Error(core::Location{dir, 0, 0}, "is not a sweep folder (no sweep.json)");
  }
  const nlohmann::json j = nlohmann::json::parse(io::ReadFileText(file), nullptr, false);
  if (j.is_discarded()) throw core::Error(core::Location{file, 0, 0}, "is not valid JSON");
  return SweepManifest::FromJson(j, file);
}

SweepPlanOptions PlanOptionsOf(const SweepManifest& manifest, const std::string& scenario_file) {
  SweepPlanOptions o;
  o.scenario_file = scenario_file;
  o.sets = manifest.sets;
  o.draws = manifest.draws;
  o.draw_count = manifest.draw_count;
  o.seeds = manifest.seeds;
  o.detector = manifest.detector;
  return o;
}

}  // namespace tofir::eval
