// The expect section (docs/testing.md): strict reading with file:line:col errors, and the
// verdicts of criteria over an events.json written by hand, each checked against the value the
// criterion's bound gives by hand.
#include "eval/testing/expectation.h"

#include <gtest/gtest.h>

#include "core/scenario.h"
#include "eval/testing/test_report.h"
#include "tests/test_util.h"

namespace tofir::eval {
namespace {

const std::string kBase =
    "name: t\n"
    "world: {type: primitives, objects: []}\n"
    "people:\n"
    "  - {name: walker, start_m: [10, 0, 0]}\n"
    "  - {name: bystander, start_m: [10, 3, 0]}\n"
    "vehicle: {type: lhd, start_m: [0, 0, 0], speed_mps: 3}\n"
    "rig: {sensors: [{name: tof, model: sr4000}]}\n"
    "expect:\n";

std::vector<Criterion> Read(const std::string& expect) {
  return ReadExpectations(core::LoadScenarioString(kBase + expect, "t.yaml"));
}

std::string ErrorOf(const std::string& expect) {
  try {
    Read(expect);
  } catch (const core::Error& e) {
    return e.what();
  }
  return "accepted";
}

TEST(Expectations, ErrorsNameFileLineColumnAndKey) {
  // The expect section starts on line 8; its criteria on line 9.
  EXPECT_EQ(ErrorOf("  colision: {equals: false}\n").rfind(
                "t.yaml:9:3: expect.colision is not a known key (did you mean 'collision'?)", 0),
            0u);
  EXPECT_EQ(ErrorOf("  collision: {min: 1}\n"),
            "t.yaml:9:15: expect.collision.min is not allowed: collision is a boolean");
  EXPECT_EQ(ErrorOf("  stop_margin_m: {equals: 1}\n"),
            "t.yaml:9:19: expect.stop_margin_m.equals is for booleans and counts; bound "
            "stop_margin_m with min and max");
  EXPECT_EQ(ErrorOf("  ttc_at_warning_s: {min: 1.7, acceptable: 2}\n"),
            "t.yaml:9:32: expect.ttc_at_warning_s.acceptable must be below min (a looser lower "
            "bound)");
  EXPECT_EQ(ErrorOf("  false_alerts: {optional: true}\n"),
            "t.yaml:9:17: expect.false_alerts needs min, max or equals");
  EXPECT_EQ(ErrorOf("  people: {walkr: {id_switches: {max: 0}}}\n"),
            "t.yaml:9:13: expect.people.walkr is not a person of this scenario (did you mean "
            "'walker'?)");
  EXPECT_EQ(ErrorOf("  people: {walker: {false_alerts: {max: 0}}}\n"),
            "t.yaml:9:22: expect.people.walker.false_alerts is a metric of the whole run; put "
            "it directly under expect");
  EXPECT_EQ(ErrorOf("  {}\n"),
            "t.yaml:9:3: expect names no criterion (docs/testing.md lists the metrics)");
}

// A closed-loop run's events.json: the walker hit at 2.1 m/s after a late warning, the
// bystander tracked from 14 m, one false alert.
nlohmann::json Events() {
  return nlohmann::json::parse(R"({
    "collisions": [{"person": "walker", "vehicle_speed_mps": 2.1}],
    "people": [{"name": "walker", "min_distance_m": 0.0},
               {"name": "bystander", "min_distance_m": 2.4}],
    "vehicle": {"impact_speed_mps": 2.1, "min_distance_m": 0.0, "stop_margin_m": null,
                "stop_s": null},
    "closed_loop": {
      "people": [
        {"name": "walker", "first_detection": {"time_s": 1.0, "range_m": 9.0},
         "first_confirmed_track": null, "detection_latency_s": null, "id_switches": 0,
         "track_rmse": {"position_m": null}},
        {"name": "bystander", "first_detection": {"time_s": 0.1, "range_m": 15.0},
         "first_confirmed_track": {"time_s": 0.3, "range_m": 14.0, "track_id": 2},
         "detection_latency_s": 0.3, "id_switches": 1, "track_rmse": {"position_m": 0.2}}],
      "alerts": [{"level": "awareness", "true_ttc_s": 3.0},
                 {"level": "intervention", "true_ttc_s": 1.2}],
      "false_alerts": 1}})");
}

TEST(Expectations, VerdictsFollowTheBounds) {
  const std::vector<Criterion> criteria = Read(
      "  collision: {equals: false}\n"
      "  impact_speed_mps: {max: 1, acceptable: 2.5}\n"
      "  ttc_at_warning_s: {min: 1.7, acceptable: 1.0}\n"
      "  warning_before_intervention: {equals: true, optional: true}\n"
      "  stop_margin_m: {min: 0}\n"
      "  range_at_confirmed_track_m: {min: 10}\n"
      "  people: {bystander: {id_switches: {max: 0}}}\n");
  const std::vector<CriterionResult> r = Judge(criteria, Events(), {"walker", "bystander"});
  ASSERT_EQ(r.size(), 8u);  // the person metric at the top gives one result per person
  EXPECT_EQ(r[0].name, "collision");
  EXPECT_EQ(r[0].actual, "true");
  EXPECT_EQ(r[0].verdict, Verdict::kFail);
  EXPECT_EQ(r[1].verdict, Verdict::kAcceptable);  // 2.1 > 1 but <= 2.5
  EXPECT_EQ(r[1].expected, "≤ 1 m/s (acceptable ≤ 2.5)");
  EXPECT_EQ(r[2].verdict, Verdict::kAcceptable);  // the intervention's 1.2 s in [1.0, 1.7)
  EXPECT_EQ(r[2].value.value(), 1.2);
  EXPECT_EQ(r[3].verdict, Verdict::kFail);  // an intervention with no warning before it
  EXPECT_TRUE(r[3].optional);
  EXPECT_FALSE(r[3].Fails());
  EXPECT_EQ(r[4].actual, "none (the vehicle did not stop)");
  EXPECT_TRUE(r[4].Fails());
  EXPECT_EQ(r[5].name, "range_at_confirmed_track_m[walker]");
  EXPECT_EQ(r[5].actual, "none (never confirmed as a track)");
  EXPECT_EQ(r[6].name, "range_at_confirmed_track_m[bystander]");
  EXPECT_EQ(r[6].verdict, Verdict::kPass);
  EXPECT_EQ(r[7].name, "id_switches[bystander]");
  EXPECT_EQ(r[7].verdict, Verdict::kFail);
}

TEST(Expectations, OpenLoopRunsHaveNoDetectorMetrics) {
  nlohmann::json events = Events();
  events.erase("closed_loop");
  const std::vector<CriterionResult> r = Judge(Read("  false_alerts: {equals: 0}\n"
                                                    "  detection_latency_s: {max: 1}\n"
                                                    "  ttc_at_warning_s: {min: 1.7}\n"),
                                               events, {"walker"});
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].verdict, Verdict::kPass);
  EXPECT_EQ(r[1].actual, "none (no detector ran (open loop))");
  EXPECT_EQ(r[2].verdict, Verdict::kFail);
}

// docs/testing.md's metric table is the catalogue's own.
TEST(ExpectationsDocs, MetricTableMatchesTheCatalogue) {
  std::string rows;
  for (const MetricInfo& m : Metrics()) {
    const char* scope = m.scope == MetricScope::kRun      ? "run"
                        : m.scope == MetricScope::kPerson ? "person"
                                                          : "run or person";
    rows += "| `" + m.name + "` | " + (m.unit.empty() ? "—" : m.unit) + " | " + scope + " | " +
            m.meaning + " |\n";
  }
  EXPECT_EQ(testing::DocsTableAfter("docs/testing.md", "## Metrics"), rows);
}

TEST(TestReport, JUnitHasOneCasePerCriterionAndEscapes) {
  ScenarioOutcome passed{"a.yaml", "a<b", "runs/a", true, "", 1.0, {}};
  CriterionResult ok;
  ok.name = "collision";
  ok.expected = "= false";
  ok.actual = "false";
  ok.verdict = Verdict::kPass;
  CriterionResult bad = ok;
  bad.name = "impact_speed_mps";
  bad.expected = "≤ 0 m/s";
  bad.actual = "2.10 m/s";
  bad.verdict = Verdict::kFail;
  passed.results = {ok, bad};
  ScenarioOutcome broken{"b.yaml", "b", "runs/b", false, "tofir run failed (exit 134)", 0, {}};
  const std::string xml = JUnitXml({passed, broken});
  EXPECT_NE(xml.find("<testsuites name=\"tofir test\" tests=\"3\" failures=\"1\" errors=\"1\">"),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("name=\"a&lt;b\""), std::string::npos);
  EXPECT_NE(xml.find("<failure message=\"actual 2.10 m/s, expected ≤ 0 m/s\""),
            std::string::npos);
  EXPECT_NE(xml.find("<error message=\"tofir run failed (exit 134)\""), std::string::npos);
  EXPECT_FALSE(passed.Passed());
  const nlohmann::json json = ResultsJson({passed, broken});
  EXPECT_FALSE(json["passed"].get<bool>());
  EXPECT_EQ(json["scenarios"][0]["failed_criteria"], 1);
}

}  // namespace
}  // namespace tofir::eval
