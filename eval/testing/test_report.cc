#include "eval/testing/test_report.h"

#include <algorithm>

#include "core/markup.h"

namespace tofir::eval {
namespace {

using core::XmlEscape;

// Columns as wide as their widest cell (UTF-8 aware, for ≥ and ≤).
std::size_t Width(const std::string& s) {
  std::size_t n = 0;
  for (unsigned char c : s) n += (c & 0xC0) != 0x80;
  return n;
}

std::string Pad(const std::string& s, std::size_t width) {
  return s + std::string(width > Width(s) ? width - Width(s) : 0, ' ');
}

std::string VerdictText(const CriterionResult& r) {
  std::string v = VerdictName(r.verdict);
  if (r.optional && r.verdict == Verdict::kFail) v += " (optional)";
  return v;
}

int Count(const ScenarioOutcome& o, bool (*pred)(const CriterionResult&)) {
  return static_cast<int>(std::count_if(o.results.begin(), o.results.end(), pred));
}

}  // namespace

bool ScenarioOutcome::Passed() const {
  return ran && std::none_of(results.begin(), results.end(),
                             [](const CriterionResult& r) { return r.Fails(); });
}

std::string ResultsTable(const std::vector<ScenarioOutcome>& outcomes) {
  std::vector<std::vector<std::string>> rows = {
      {"scenario", "criterion", "actual", "expected", "verdict"}};
  for (const ScenarioOutcome& o : outcomes) {
    if (!o.ran) {
      rows.push_back({o.name, "(run)", o.error, "finishes", "error"});
      continue;
    }
    for (const CriterionResult& r : o.results) {
      rows.push_back({o.name, r.name, r.actual, r.expected, VerdictText(r)});
    }
  }
  std::vector<std::size_t> width(rows[0].size(), 0);
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], Width(row[c]));
  }
  std::string text;
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t c = 0; c < row.size(); ++c) {
      line += c + 1 < row.size() ? Pad(row[c], width[c]) + "  " : row[c];
    }
    text += line + "\n";
  }
  return text;
}

std::string JUnitXml(const std::vector<ScenarioOutcome>& outcomes) {
  int tests = 0, failures = 0, errors = 0;
  std::string suites;
  for (const ScenarioOutcome& o : outcomes) {
    const std::string suite_name = XmlEscape(o.name);
    std::string cases;
    int suite_tests = 0, suite_failures = 0, suite_errors = 0;
    if (!o.ran) {
      suite_tests = suite_errors = 1;
      cases += "    <testcase classname=\"" + suite_name + "\" name=\"run\">\n" +
               "      <error message=\"" + XmlEscape(o.error) + "\">run folder: " +
               XmlEscape(o.run_dir) + "</error>\n    </testcase>\n";
    }
    for (const CriterionResult& r : o.results) {
      ++suite_tests;
      cases += "    <testcase classname=\"" + suite_name + "\" name=\"" + XmlEscape(r.name) + "\">\n";
      const std::string note = "actual " + r.actual + ", expected " + r.expected;
      if (r.Fails()) {
        ++suite_failures;
        cases += "      <failure message=\"" + XmlEscape(note) + "\" type=\"criterion\">" +
                 XmlEscape(note) + "; run folder: " + XmlEscape(o.run_dir) + "</failure>\n";
      } else {
        cases += "      <system-out>" + XmlEscape(VerdictText(r) + ": " + note) +
                 "</system-out>\n";
      }
      cases += "    </testcase>\n";
    }
    tests += suite_tests, failures += suite_failures, errors += suite_errors;
    suites += "  <testsuite name=\"" + suite_name + "\" tests=\"" + std::to_string(suite_tests) +
              "\" failures=\"" + std::to_string(suite_failures) + "\" errors=\"" +
              std::to_string(suite_errors) + "\" file=\"" + XmlEscape(o.file) + "\">\n" + cases +
              "  </testsuite>\n";
  }
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"tofir test\" tests=\"" +
         std::to_string(tests) + "\" failures=\"" + std::to_string(failures) + "\" errors=\"" +
         std::to_string(errors) + "\">\n" + suites + "</testsuites>\n";
}

nlohmann::json ResultsJson(const std::vector<ScenarioOutcome>& outcomes) {
  nlohmann::json scenarios = nlohmann::json::array();
  bool passed = true;
  for (const ScenarioOutcome& o : outcomes) {
    nlohmann::json criteria = nlohmann::json::array();
    for (const CriterionResult& r : o.results) {
      criteria.push_back({{"criterion", r.name},
                          {"actual", r.actual},
                          {"value", r.value ? nlohmann::json(*r.value) : nlohmann::json()},
                          {"expected", r.expected},
                          {"verdict", VerdictName(r.verdict)},
                          {"optional", r.optional}});
    }
    passed = passed && o.Passed();
    scenarios.push_back({{"file", o.file},
                         {"name", o.name},
                         {"run_dir", o.run_dir},
                         {"ran", o.ran},
                         {"error", o.ran ? nlohmann::json() : nlohmann::json(o.error)},
                         {"passed", o.Passed()},
                         {"failed_criteria", Count(o, [](const CriterionResult& r) {
                            return r.Fails();
                          })},
                         {"criteria", criteria}});
  }
  return {{"version", 1}, {"passed", passed}, {"scenarios", scenarios}};
}

}  // namespace tofir::eval
