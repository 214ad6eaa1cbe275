#include "eval/testing/expectation.h"

#include <algorithm>

namespace tofir::eval {
namespace {

std::string Number(double v, const MetricInfo& metric) {
  return core::FormatNumber(v) + (metric.unit.empty() ? "" : " " + metric.unit);
}

// One criterion map: {min | max | equals, acceptable, optional}.
Criterion ReadCriterion(const core::ConfigNode& node, const MetricInfo& metric,
                        const std::string& person) {
  if (!node.IsMap()) node.Fail("must be a map of min, max, equals, acceptable, optional");
  Criterion c;
  c.metric = metric.name;
  c.person = person;
  c.where = node.location();
  if (metric.kind == MetricKind::kBoolean) {
    if (node.Has("min")) node.FailKey("min", "is not allowed: " + metric.name + " is a boolean");
    if (node.Has("max")) node.FailKey("max", "is not allowed: " + metric.name + " is a boolean");
    if (node.Has("equals")) c.equals = node.Get<bool>("equals") ? 1.0 : 0.0;
  } else {
    c.min = node.GetOptional<double>("min");
    c.max = node.GetOptional<double>("max");
    if (node.Has("equals")) {
      if (metric.kind == MetricKind::kReal) {
        node.FailKey("equals", "is for booleans and counts; bound " + metric.name +
                                   " with min and max");
      }
      c.equals = node.GetInt("equals", 0, 0, 1000000);
    }
  }
  c.acceptable = node.GetOptional<double>("acceptable");
  c.optional = node.Get<bool>("optional", false);
  node.Finish();
  if (c.equals && (c.min || c.max)) node.FailKey("equals", "excludes min and max");
  if (!c.equals && !c.min && !c.max) {
    node.Fail(metric.kind == MetricKind::kBoolean ? "needs equals: true or false"
                                                  : "needs min, max or equals");
  }
  if (c.min && c.max && *c.min > *c.max) node.FailKey("min", "is above max");
  if (c.acceptable) {
    if (c.equals || (c.min && c.max)) {
      node.FailKey("acceptable", "needs a single bound (min or max) to loosen");
    }
    if (c.min && *c.acceptable >= *c.min) {
      node.FailKey("acceptable", "must be below min (a looser lower bound)");
    }
    if (c.max && *c.acceptable <= *c.max) {
      node.FailKey("acceptable", "must be above max (a looser upper bound)");
    }
  }
  return c;
}

// The criteria of one map of metric keys (the expect section, or one person's map under
// people:); `person` empty for the section itself.
void ReadCriteria(const core::ConfigNode& node, const std::string& person,
                  std::vector<Criterion>* out) {
  for (const MetricInfo& metric : Metrics()) {
    if (!node.Has(metric.name)) continue;
    if (!person.empty() && metric.scope == MetricScope::kRun) {
      node.FailKey(metric.name, "is a metric of the whole run; put it directly under expect");
    }
    out->push_back(ReadCriterion(node.Child(metric.name), metric, person));
  }
}

void ReadPeople(const core::ConfigNode& node, const core::Scenario& scenario,
                std::vector<Criterion>* out) {
  if (!node.IsMap()) node.Fail("must map person names to their criteria");
  std::vector<std::string> names;
  for (const core::PersonConfig& p : scenario.people) names.push_back(p.name);
  for (const std::string& key : node.Keys()) {
    if (std::find(names.begin(), names.end(), key) == names.end()) {
      const std::string nearest = core::NearestWord(key, names);
      node.FailKey(key, "is not a person of this scenario" +
                            (nearest.empty() ? std::string() : " (did you mean '" + nearest + "'?)"));
    }
    const core::ConfigNode person = node.Child(key);
    if (!person.IsMap()) person.Fail("must be a map of metrics to criteria");
    ReadCriteria(person, key, out);
    person.Finish();
  }
}

bool Meets(double v, const std::optional<double>& min, const std::optional<double>& max) {
  return (!min || v >= *min) && (!max || v <= *max);
}

CriterionResult JudgeOne(const Criterion& c, const MetricInfo& metric, const MetricValue& actual,
                         const std::string& person) {
  CriterionResult r;
  r.name = person.empty() ? c.metric : c.metric + "[" + person + "]";
  r.expected = c.ExpectedText();
  r.optional = c.optional;
  r.value = actual.value;
  if (!actual.value) {
    r.actual = "none (" + actual.why_absent + ")";
    r.verdict = Verdict::kFail;
    return r;
  }
  const double v = *actual.value;
  r.actual = FormatMetricValue(metric, v);
  if (c.equals) {
    r.verdict = v == *c.equals ? Verdict::kPass : Verdict::kFail;
  } else if (Meets(v, c.min, c.max)) {
    r.verdict = Verdict::kPass;
  } else if (c.acceptable && (c.min ? v >= *c.acceptable : v <= *c.acceptable)) {
    r.verdict = Verdict::kAcceptable;
  } else {
    r.verdict = Verdict::kFail;
  }
  return r;
}

}  // namespace

std::string Criterion::ExpectedText() const {
  const MetricInfo& m = *FindMetric(metric);
  std::string text;
  if (equals) {
    text = "= " + FormatMetricValue(m, *equals);
  } else if (min && max) {
    text = "in [" + core::FormatNumber(*min) + ", " + Number(*max, m) + "]";
  } else if (min) {
    text = "≥ " + Number(*min, m);
  } else {
    text = "≤ " + Number(*max, m);
  }
  if (acceptable) text += std::string(" (acceptable ") + (min ? "≥ " : "≤ ") +
                          core::FormatNumber(*acceptable) + ")";
  if (optional) text += " (optional)";
  return text;
}

std::vector<Criterion> ReadExpectations(const core::Scenario& scenario) {
  std::vector<Criterion> criteria;
  if (!scenario.expect_section) return criteria;
  const core::ConfigNode& node = *scenario.expect_section;
  if (!node.IsMap()) node.Fail("must be a map of metrics to criteria (docs/testing.md)");
  ReadCriteria(node, "", &criteria);
  if (node.Has("people")) ReadPeople(node.Child("people"), scenario, &criteria);
  node.Finish();
  if (criteria.empty()) node.Fail("names no criterion (docs/testing.md lists the metrics)");
  return criteria;
}

const char* VerdictName(Verdict verdict) {
  switch (verdict) {
    case Verdict::kPass: return "pass";
    case Verdict::kAcceptable: return "acceptable";
    case Verdict::kFail: return "fail";
  }
  return "fail";
}

std::vector<CriterionResult> Judge(const std::vector<Criterion>& criteria,
                                   const nlohmann::json& events,
                                   const std::vector<std::string>& people) {
  std::vector<CriterionResult> results;
  for (const Criterion& c : criteria) {
    const MetricInfo& metric = *FindMetric(c.metric);
    if (!c.person.empty()) {
      results.push_back(JudgeOne(c, metric, PersonMetric(events, c.metric, c.person), c.person));
    } else if (metric.scope == MetricScope::kPerson) {
      for (const std::string& p : people) {
        results.push_back(JudgeOne(c, metric, PersonMetric(events, c.metric, p), p));
      }
    } else {
      results.push_back(JudgeOne(c, metric, RunMetric(events, c.metric), ""));
    }
  }
  return results;
}

}  // namespace tofir::eval
