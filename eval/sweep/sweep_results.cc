#include "eval/sweep/sweep_results.h"

#include <cstdlib>

#include "core/error.h"
#include "core/paths.h"
#include "eval/testing/expectation.h"
#include "eval/testing/run_metrics.h"

namespace tofir::eval {
namespace {

constexpr double kKmhPerMps = 3.6;

bool HasRunScope(const MetricInfo& m) { return m.scope != MetricScope::kPerson; }
bool HasPersonScope(const MetricInfo& m) { return m.scope != MetricScope::kRun; }

std::string Field(const MetricInfo& metric, const MetricValue& v) {
  if (!v.value) return "";
  if (metric.kind == MetricKind::kBoolean) return *v.value != 0 ? "true" : "false";
  return ShortestNumber(*v.value);
}

// expect and expect_failed: the verdict and "criterion: actual (expected ...)" of each failure.
std::pair<std::string, std::string> ExpectFields(const core::Scenario& copy,
                                                 const nlohmann::json& events) {
  const std::vector<Criterion> criteria = ReadExpectations(copy);
  if (criteria.empty()) return {"", ""};
  std::vector<std::string> people;
  for (const core::PersonConfig& p : copy.people) people.push_back(p.name);
  std::string failed;
  for (const CriterionResult& r : Judge(criteria, events, people)) {
    if (!r.Fails()) continue;
    failed +=
        (failed.empty() ? "" : "; ") + r.name + ": " + r.actual + " (expected " + r.expected + ")";
  }
  return {failed.empty() ? "pass" : "fail", failed};
}

}  // namespace

CsvRecord ResultColumns(const SweepPlan& plan) {
  CsvRecord columns = {"run"};
  for (const std::string& key : plan.SettingKeys()) columns.push_back(key);
  columns.insert(columns.end(), {"seed", "tofir_version"});
  for (const MetricInfo& m : Metrics()) {
    if (HasRunScope(m)) columns.push_back(m.name);
  }
  columns.push_back("impact_speed_kmh");
  for (const MetricInfo& m : Metrics()) {
    if (!HasPersonScope(m)) continue;
    for (const std::string& person : plan.people()) columns.push_back(m.name + "[" + person + "]");
  }
  if (plan.has_expectations()) columns.insert(columns.end(), {"expect", "expect_failed"});
  columns.push_back("error");
  return columns;
}

CsvRecord ResultRow(const SweepPlan& plan, const SweepRun& run, const nlohmann::json* events,
                    const core::Scenario& copy, const std::string& error) {
  CsvRecord row = {std::to_string(run.index)};
  row.insert(row.end(), run.values.begin(), run.values.end());
  row.insert(row.end(), {std::to_string(run.seed), core::Version()});
  for (const MetricInfo& m : Metrics()) {
    if (HasRunScope(m)) row.push_back(events ? Field(m, RunMetric(*events, m.name)) : "");
  }
  const MetricValue impact = events ? RunMetric(*events, "impact_speed_mps") : MetricValue{};
  row.push_back(impact.value ? ShortestNumber(*impact.value * kKmhPerMps) : "");
  for (const MetricInfo& m : Metrics()) {
    if (!HasPersonScope(m)) continue;
    for (const std::string& person : plan.people()) {
      row.push_back(events ? Field(m, PersonMetric(*events, m.name, person)) : "");
    }
  }
  if (plan.has_expectations()) {
    const auto [verdict, failed] =
        events ? ExpectFields(copy, *events) : std::pair<std::string, std::string>{"", ""};
    row.insert(row.end(), {verdict, failed});
  }
  row.push_back(error);
  return row;
}

int64_t RowRunIndex(const CsvRecord& row, const std::string& file) {
  char* end = nullptr;
  const long long k = row.empty() ? -1 : std::strtoll(row[0].c_str(), &end, 10);
  if (row.empty() || row[0].empty() || *end != '\0' || k < 0) {
    throw core::Error(core::Location{file, 0, 0},
                      "has a row whose run is not an index: '" + (row.empty() ? "" : row[0]) + "'");
  }
  return k;
}

}  // namespace tofir::eval
