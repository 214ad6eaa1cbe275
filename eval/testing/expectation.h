// A scenario's `expect:` section (docs/testing.md): pass/fail criteria over its run's metrics
// (eval/testing/run_metrics.h), after CARLA ScenarioRunner's success / acceptable / failure
// pattern. A criterion bounds one metric with `min`, `max` (or both) or `equals`; `acceptable`
// is a looser bound that still passes, marked acceptable; an `optional` criterion is reported
// but never fails the scenario.
//
//   expect:
//     collision: {equals: false}
//     ttc_at_warning_s: {min: 1.7, acceptable: 1.0}
//     range_at_confirmed_track_m: {min: 8}       # every person
//     people:
//       walker: {id_switches: {max: 0}}           # that person only
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/config_reader.h"
#include "core/scenario.h"
#include "eval/testing/run_metrics.h"

namespace tofir::eval {

struct Criterion {
  std::string metric;
  std::string person;  // empty: the run (or, for a person metric, every person)
  std::optional<double> min, max, equals;
  std::optional<double> acceptable;
  bool optional = false;
  core::Location where;

  // "≥ 1.7 s", "≤ 0 m/s (acceptable ≤ 2.8)", "= false", "in [1, 2] m".
  std::string ExpectedText() const;
};

// The criteria of a scenario's expect section, read strictly (core::Error at the key's
// file:line:col); empty without the section.
std::vector<Criterion> ReadExpectations(const core::Scenario& scenario);

enum class Verdict { kPass, kAcceptable, kFail };
const char* VerdictName(Verdict verdict);  // "pass" | "acceptable" | "fail"

struct CriterionResult {
  std::string name;  // "collision", "range_at_confirmed_track_m[walker]"
  std::string expected;
  std::string actual;  // the value as printed, or "none (why)"
  std::optional<double> value;
  Verdict verdict = Verdict::kFail;
  bool optional = false;
  // Whether this result fails the scenario.
  bool Fails() const { return verdict == Verdict::kFail && !optional; }
};

// Judges the criteria against a run's events.json; a criterion over every person gives one
// result per person of `people` (scenario order).
std::vector<CriterionResult> Judge(const std::vector<Criterion>& criteria,
                                   const nlohmann::json& events,
                                   const std::vector<std::string>& people);

}  // namespace tofir::eval
