// What `tofir test` reports (docs/testing.md): per scenario its run and the verdict of each
// criterion, as a text table, JUnit XML (one test case per criterion) and JSON.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/testing/expectation.h"

namespace tofir::eval {

struct ScenarioOutcome {
  std::string file;     // as found
  std::string name;     // the scenario's name
  std::string run_dir;  // its `tofir run` folder
  bool ran = false;     // the run finished and its events.json was read
  std::string error;    // why not
  double wall_s = 0;
  std::vector<CriterionResult> results;

  // It ran and no required criterion failed.
  bool Passed() const;
};

// Scenario, criterion, actual, expected and verdict, one row per criterion (a run that failed
// is one row), columns aligned.
std::string ResultsTable(const std::vector<ScenarioOutcome>& outcomes);
// One <testsuite> per scenario, one <testcase> per criterion: a failure names actual and
// expected; an acceptable or optional-failed result passes with the note in <system-out>; a run
// that failed is an <error>.
std::string JUnitXml(const std::vector<ScenarioOutcome>& outcomes);
nlohmann::json ResultsJson(const std::vector<ScenarioOutcome>& outcomes);

}  // namespace tofir::eval
