#include "app/test_commands.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "app/child_runs.h"
#include "core/error.h"
#include "detector/person_pipeline.h"
#include "eval/run/scenario_session.h"
#include "eval/testing/test_report.h"
#include "io/atomic_file.h"

namespace tofir::app {
namespace {

namespace fs = std::filesystem;

struct TestArgs {
  std::vector<std::string> paths;
  std::string out = "tofir-test-runs";
  std::string junit;
  std::string json;
  int jobs = 0;
  std::string detector;
  std::string response;
  bool previews = false;
  sensors::RenderQuality quality = sensors::RenderQuality::kStandard;
};

// One scenario to test: its file, criteria and run folder.
struct TestCase {
  std::string file;
  std::string name;
  std::string run_dir;
  std::vector<std::string> people;
  std::vector<eval::Criterion> criteria;
};

// The scenario files of the paths: files as given, folders searched for *.yaml (sorted), each
// with its run folder's name (the path below the folder, without .yaml).
std::vector<std::pair<std::string, std::string>> ScenarioFiles(
    const std::vector<std::string>& paths) {
  std::vector<std::pair<std::string, std::string>> files;
  for (const std::string& path : paths) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
      std::vector<fs::path> found;
      for (const auto& entry : fs::recursive_directory_iterator(path, ec)) {
        if (entry.is_regular_file() && entry.path().extension() == ".yaml") {
          found.push_back(entry.path());
        }
      }
      std::sort(found.begin(), found.end());
      if (found.empty()) throw core::Error(core::Location{path, 0, 0}, "holds no *.yaml scenario");
      for (const fs::path& f : found) {
        files.emplace_back(f.string(), fs::relative(f, path).replace_extension().string());
      }
    } else if (fs::is_regular_file(path, ec)) {
      files.emplace_back(path, fs::path(path).stem().string());
    } else {
      throw core::Error(core::Location{path, 0, 0}, "is neither a scenario file nor a folder");
    }
  }
  return files;
}

// Every scenario read and its criteria checked before anything runs (bad input: exit 2).
std::vector<TestCase> LoadTestCases(const TestArgs& args) {
  std::vector<TestCase> cases;
  std::set<std::string> run_dirs;
  for (const auto& [file, run_name] : ScenarioFiles(args.paths)) {
    const core::Scenario scenario = eval::LoadScenarioOrDefault(file);
    TestCase c;
    c.file = file;
    c.name = scenario.name;
    c.run_dir = (fs::path(args.out) / run_name).string();
    c.criteria = eval::ReadExpectations(scenario);
    if (c.criteria.empty()) {
      throw core::Error(core::Location{file, 1, 1},
                        "has no expect section: tofir test needs criteria (docs/testing.md)");
    }
    if (!run_dirs.insert(c.run_dir).second) {
      throw core::Error(core::Location{file, 0, 0},
                        "its run folder " + c.run_dir + " is another scenario's too");
    }
    for (const core::PersonConfig& p : scenario.people) c.people.push_back(p.name);
    cases.push_back(std::move(c));
  }
  return cases;
}

ChildRun RunOf(const TestCase& c, const TestArgs& args, int threads) {
  ChildRun run;
  run.args = {"run", c.file, "--out", c.run_dir, "--threads", std::to_string(threads)};
  if (!args.previews) run.args.push_back("--no-previews");
  if (!args.detector.empty()) run.args.insert(run.args.end(), {"--detector", args.detector});
  if (!args.response.empty()) run.args.insert(run.args.end(), {"--response", args.response});
  if (args.quality != sensors::RenderQuality::kStandard) {
    run.args.insert(run.args.end(), {"--quality", sensors::RenderQualityName(args.quality)});
  }
  run.log_file = c.run_dir + ".log";
  return run;
}

eval::ScenarioOutcome Judge(const TestCase& c, const ChildOutcome& child, const std::string& log) {
  eval::ScenarioOutcome o;
  o.file = c.file;
  o.name = c.name;
  o.run_dir = c.run_dir;
  o.wall_s = child.wall_s;
  o.error = FailureOf(child, log);
  if (!o.error.empty()) return o;
  std::ifstream in(fs::path(c.run_dir) / "events.json");
  nlohmann::json events = nlohmann::json::parse(in, nullptr, false);
  if (events.is_discarded()) {
    o.error = "cannot read " + (fs::path(c.run_dir) / "events.json").string();
    return o;
  }
  o.ran = true;
  o.results = eval::Judge(c.criteria, events, c.people);
  return o;
}

void PrintDone(const eval::ScenarioOutcome& o, std::size_t done, std::size_t total) {
  int failed = 0;
  for (const eval::CriterionResult& r : o.results) failed += r.Fails();
  const std::string verdict = !o.ran       ? "ERROR: " + o.error
                              : o.Passed() ? "pass"
                                           : "FAIL (" + std::to_string(failed) + " of " +
                                                 std::to_string(o.results.size()) + " criteria)";
  std::fprintf(stderr, "tofir test: [%zu/%zu] %s: %s (%.1f s)\n", done, total, o.name.c_str(),
               verdict.c_str(), o.wall_s);
}

int Test(const TestArgs& args) {
  const std::vector<TestCase> cases = LoadTestCases(args);
  const ChildSlots slots = ShareCores(args.jobs, 0, cases.size());
  std::error_code ec;
  fs::create_directories(args.out, ec);
  if (ec) throw core::Error(core::Location{args.out, 0, 0}, "cannot create: " + ec.message());
  std::vector<ChildRun> runs;
  for (const TestCase& c : cases) {
    fs::create_directories(fs::path(c.run_dir).parent_path(), ec);
    runs.push_back(RunOf(c, args, slots.threads));
  }
  std::fprintf(stderr, "tofir test: %zu scenarios, %d at a time, %d thread%s each, runs in %s\n",
               cases.size(), slots.jobs, slots.threads, slots.threads == 1 ? "" : "s",
               args.out.c_str());
  std::vector<eval::ScenarioOutcome> outcomes(cases.size());
  std::size_t done = 0;
  RunChildren(runs, slots.jobs, [&](std::size_t i, const ChildOutcome& child) {
    outcomes[i] = Judge(cases[i], child, runs[i].log_file);
    PrintDone(outcomes[i], ++done, cases.size());
  });
  std::printf("%s", eval::ResultsTable(outcomes).c_str());
  if (!args.junit.empty()) {
    MakeParentFolder(args.junit);
    io::WriteFileAtomic(args.junit, eval::JUnitXml(outcomes));
  }
  if (!args.json.empty()) {
    MakeParentFolder(args.json);
    io::WriteFileAtomic(args.json, eval::ResultsJson(outcomes).dump(2) + "\n");
  }
  const auto passed = std::count_if(outcomes.begin(), outcomes.end(),
                                    [](const eval::ScenarioOutcome& o) { return o.Passed(); });
  std::printf("%ld of %zu scenarios passed\n", static_cast<long>(passed), outcomes.size());
  return passed == static_cast<long>(outcomes.size()) ? 0 : 1;
}

}  // namespace

void AddTestCommands(CLI::App& app, CommandTable& table) {
  auto args = std::make_shared<TestArgs>();
  CLI::App* test = app.add_subcommand(
      "test",
      "Run scenarios headless (`tofir run` each, in parallel) and judge each against its "
      "expect: section; prints scenario, criterion, actual, expected and verdict. Exit 0 when "
      "every required criterion passes, 1 when one fails or a run fails, 2 for bad input "
      "(docs/testing.md).");
  test->add_option("PATH", args->paths, "scenario files, or folders searched for *.yaml")
      ->required()
      ->check(kNonEmptyPath);
  test->add_option("--out", args->out,
                   "folder of the runs, one `tofir run` folder per scenario (default "
                   "tofir-test-runs)")
      ->check(kNonEmptyPath);
  test->add_option("--junit", args->junit, "write a JUnit XML report (one test case per criterion)")
      ->check(kNonEmptyPath);
  test->add_option("--json", args->json, "write the results as JSON")->check(kNonEmptyPath);
  test->add_option("--jobs", args->jobs, "scenarios run at once (default: one per core)")
      ->check(kWholeNumber)
      ->check(CLI::Range(1, 256));
  test->add_option("--detector", args->detector,
                   "run every scenario with this detector instead of its detector.pipeline")
      ->check(CLI::IsMember(detector::PipelineKindNames()));
  test->add_option("--response", args->response,
                   "run every scenario with this response instead of its detector.response")
      ->check(CLI::IsMember({"warning", "intervention"}));
  test->add_flag("--previews", args->previews, "also write the chase/top/rig previews");
  AddQualityOption(test, &args->quality);
  table.Add(test, [args] { return Test(*args); });
}

}  // namespace tofir::app
