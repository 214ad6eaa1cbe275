// The outcome metrics a scenario's `expect:` section judges (docs/testing.md "Metrics"), read
// from a finished run's events.json. Each metric is one number: booleans are 0 or 1, counts are
// whole numbers. A metric a run has no value for (no warning was raised, nobody was tracked, no
// detector ran) is absent, with the reason.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tofir::eval {

enum class MetricKind { kBoolean, kCount, kReal };

// Which outcome a metric describes: the whole run, one person, or either (a run-level value
// that also exists per person, such as min_distance_m).
enum class MetricScope { kRun, kPerson, kRunOrPerson };

struct MetricInfo {
  std::string name;
  std::string unit;  // "m", "s", "m/s" or "" for booleans and counts
  MetricKind kind = MetricKind::kReal;
  MetricScope scope = MetricScope::kRun;
  std::string meaning;
};

// Every metric, in the order docs/testing.md lists them.
const std::vector<MetricInfo>& Metrics();
std::vector<std::string> MetricNames();
// The metric called `name`, or null.
const MetricInfo* FindMetric(const std::string& name);

struct MetricValue {
  std::optional<double> value;
  std::string why_absent;  // when there is no value
};

// The run-level value of a metric (scope kRun or kRunOrPerson).
MetricValue RunMetric(const nlohmann::json& events, const std::string& metric);
// One person's value of a metric (scope kPerson or kRunOrPerson).
MetricValue PersonMetric(const nlohmann::json& events, const std::string& metric,
                         const std::string& person);

// A value as the test table prints it: "true"/"false", a count, or a real with its unit.
std::string FormatMetricValue(const MetricInfo& metric, double value);

}  // namespace tofir::eval
