#include "eval/sweep/sweep_plan.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <tuple>

#include "core/error.h"
#include "core/rng.h"
#include "eval/run/scenario_session.h"
#include "eval/sweep/csv_table.h"
#include "io/atomic_file.h"

namespace tofir::eval {
namespace {

using Kind = NumberDistribution::Kind;

// "KEY=REST" split at the first '='; core::Error naming the option otherwise.
std::pair<std::string, std::string> SplitAssignment(const std::string& text, const char* option,
                                                    const char* form) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw core::Error(std::string(option) + " must be " + form + ", got '" + text + "'");
  }
  const std::string key = text.substr(0, eq);
  ParseKeyPath(key);  // a malformed path is an error here already
  return {key, text.substr(eq + 1)};
}

// Values separated by commas outside [..], {..} and quotes.
std::vector<std::string> SplitValues(const std::string& text) {
  std::vector<std::string> values;
  std::string value;
  int depth = 0;
  char quote = 0;
  for (char c : text) {
    if (quote) {
      quote = c == quote ? 0 : quote;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    } else if (c == ',' && depth == 0) {
      values.push_back(value);
      value.clear();
      continue;
    }
    value += c;
  }
  values.push_back(value);
  return values;
}

double ParseNumber(const std::string& text, const std::string& option) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0') {
    throw core::Error("--draw " + option + ": '" + text + "' is not a number");
  }
  return v;
}

// Whether one path is the other or lies inside it (their order would decide the copy).
bool Overlap(const std::string& a, const std::string& b) {
  const std::vector<KeyPathStep> pa = ParseKeyPath(a), pb = ParseKeyPath(b);
  const std::size_t n = std::min(pa.size(), pb.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (pa[i].key != pb[i].key || pa[i].index != pb[i].index) return false;
  }
  return true;
}

// A setting's message: the option that gave the value, then the reader's words.
[[noreturn]] void Rethrow(const std::string& what, const core::Error& e) {
  throw core::Error(what + ": " + e.message());
}

}  // namespace

SweepAxis ParseSweepAxis(const std::string& text) {
  SweepAxis axis;
  axis.text = text;
  std::string values;
  std::tie(axis.key, values) = SplitAssignment(text, "--set", "KEY=V1,V2,...");
  axis.values = SplitValues(values);
  for (std::size_t i = 0; i < axis.values.size(); ++i) {
    if (axis.values[i].empty()) throw core::Error("--set " + text + ": a value is empty");
    if (std::find(axis.values.begin(), axis.values.begin() + i, axis.values[i]) !=
        axis.values.begin() + i) {
      throw core::Error("--set " + text + ": the value " + axis.values[i] + " is given twice");
    }
  }
  return axis;
}

SweepDraw ParseSweepDraw(const std::string& text) {
  SweepDraw draw;
  draw.text = text;
  std::string spec;
  std::tie(draw.key, spec) = SplitAssignment(text, "--draw", "KEY=uniform:A:B (docs/sweep.md)");
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const std::size_t colon = spec.find(':', start);
    parts.push_back(spec.substr(start, colon - start));
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  const std::string kind = parts.front();
  if (kind == "choice") {
    if (parts.size() < 2) throw core::Error("--draw " + text + ": choice needs values");
    draw.is_choice = true;
    draw.choice.values.assign(parts.begin() + 1, parts.end());
    return draw;
  }
  static const std::vector<std::pair<std::string, Kind>> kKinds = {
      {"uniform", Kind::kUniform},
      {"log_uniform", Kind::kLogUniform},
      {"int_uniform", Kind::kIntUniform},
      {"normal", Kind::kNormal}};
  const auto it =
      std::find_if(kKinds.begin(), kKinds.end(), [&](const auto& k) { return k.first == kind; });
  if (it == kKinds.end() || parts.size() != 3) {
    throw core::Error("--draw " + text +
                      ": must be uniform:A:B, log_uniform:A:B, int_uniform:A:B, normal:MEAN:SD "
                      "or choice:V1:V2:...");
  }
  NumberDistribution& d = draw.number;
  d.kind = it->second;
  d.a = ParseNumber(parts[1], text);
  d.b = ParseNumber(parts[2], text);
  const bool ok = d.kind == Kind::kNormal       ? d.b > 0
                  : d.kind == Kind::kLogUniform ? d.a > 0 && d.a < d.b
                  : d.kind == Kind::kIntUniform
                      ? d.a <= d.b && d.a == std::floor(d.a) && d.b == std::floor(d.b)
                      : d.a < d.b;
  if (!ok) {
    throw core::Error("--draw " + text +
                      ": needs A < B (whole numbers A <= B for int_uniform, 0 < A for "
                      "log_uniform, SD > 0 for normal)");
  }
  return draw;
}

core::Scenario ReadScenarioCopy(const std::string& text, const std::string& file_name) {
  core::Scenario scenario = core::LoadScenarioString(text, file_name);
  CheckScenarioSections(scenario);
  return scenario;
}

SweepPlan::SweepPlan(const SweepPlanOptions& options)
    : scenario_file_(options.scenario_file),
      scenario_text_(io::ReadFileText(options.scenario_file)),
      detector_(options.detector),
      base_(scenario_text_, scenario_file_) {
  // The base scenario must be good on its own (errors at its file:line:col).
  const core::Scenario base = ReadScenarioCopy(scenario_text_, scenario_file_);
  for (const std::string& s : options.sets) axes_.push_back(ParseSweepAxis(s));
  for (const std::string& s : options.draws) draws_.push_back(ParseSweepDraw(s));
  if (axes_.empty() && draws_.empty()) throw core::Error("tofir sweep needs a --set or --draw");
  if (!draws_.empty() && options.draw_count < 1) {
    throw core::Error("--draw needs --draws N (the number of draws, N >= 1)");
  }
  if (draws_.empty() && options.draw_count > 0) throw core::Error("--draws needs a --draw");
  draw_count_ = draws_.empty() ? 1 : options.draw_count;
  draw_seed_ = base.seed;

  // Keys: each once, none inside another, not the ones the options set.
  std::vector<std::string> keys = SettingKeys();
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (keys[i] == "seed" || Overlap(keys[i], "seed")) {
      throw core::Error("the seed is not a --set or --draw key: use --repeats N or --seeds");
    }
    if (!detector_.empty() && Overlap(keys[i], "detector.pipeline")) {
      throw core::Error("--set " + keys[i] + " and --detector both set detector.pipeline");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (Overlap(keys[i], keys[j])) {
        throw core::Error("the keys " + keys[j] + " and " + keys[i] +
                          " overlap: set each node once");
      }
    }
  }

  if (options.repeats > 0 && !options.seeds.empty()) {
    throw core::Error("--repeats and --seeds exclude each other");
  }
  seeds_ = options.seeds;
  if (seeds_.empty()) {
    for (int r = 0; r < std::max(1, options.repeats); ++r) seeds_.push_back(base.seed + r);
  }
  CheckAxisValues();
  CheckPoints();
}

std::vector<std::string> SweepPlan::SettingKeys() const {
  std::vector<std::string> keys;
  for (const SweepAxis& a : axes_) keys.push_back(a.key);
  for (const SweepDraw& d : draws_) keys.push_back(d.key);
  return keys;
}

int64_t SweepPlan::PointCount() const {
  int64_t n = draw_count_;
  for (const SweepAxis& a : axes_) n *= static_cast<int64_t>(a.values.size());
  return n;
}

SweepRun SweepPlan::Run(int64_t index) const {
  SweepRun run;
  run.index = index;
  const int64_t seeds = static_cast<int64_t>(seeds_.size());
  run.seed = seeds_[index % seeds];
  run.point = index / seeds;
  // The axes' values: the last axis varies fastest, after the draws.
  int64_t rest = run.point / draw_count_;
  run.values.resize(axes_.size());
  for (std::size_t a = axes_.size(); a-- > 0;) {
    const int64_t n = static_cast<int64_t>(axes_[a].values.size());
    run.values[a] = axes_[a].values[rest % n];
    rest /= n;
  }
  for (const std::string& v : DrawValues(run.point % draw_count_)) run.values.push_back(v);
  return run;
}

// Draw d of a key comes from its own stream (scenario seed, dataset stream, d, key), so adding a
// draw key or more draws leaves the others' values as they were.
std::vector<std::string> SweepPlan::DrawValues(int64_t draw) const {
  std::vector<std::string> values;
  for (const SweepDraw& d : draws_) {
    core::KeyHash key(
        {draw_seed_, static_cast<uint64_t>(core::Stream::kDataset), static_cast<uint64_t>(draw)});
    for (unsigned char c : d.key) key = key.Then(c);
    core::Rng rng(key.value());
    values.push_back(d.is_choice ? d.choice.Draw(rng) : ShortestNumber(d.number.Draw(rng)));
  }
  return values;
}

YamlDocument SweepPlan::PointDocument(const SweepRun& run) const {
  YamlDocument doc = base_;
  const std::vector<std::string> keys = SettingKeys();
  for (std::size_t k = 0; k < keys.size(); ++k) {
    try {
      doc.Set(keys[k], run.values[k]);
    } catch (const core::Error& e) {
      Rethrow(
          k < axes_.size() ? "--set " + axes_[k].text : "--draw " + draws_[k - axes_.size()].text,
          e);
    }
  }
  if (!detector_.empty()) doc.Set("detector.pipeline", detector_);
  return doc;
}

std::string SweepPlan::ScenarioText(const SweepRun& run) const {
  YamlDocument doc = PointDocument(run);
  doc.Set("seed", std::to_string(run.seed));
  return doc.Emit();
}

// Each --set value alone on the base: a value the reader rejects is that --set's fault.
void SweepPlan::CheckAxisValues() const {
  for (const SweepAxis& axis : axes_) {
    for (const std::string& value : axis.values) {
      YamlDocument doc = base_;
      try {
        doc.Set(axis.key, value);
      } catch (const core::Error& e) {
        Rethrow("--set " + axis.text, e);  // the path: every value's
      }
      try {
        ReadScenarioCopy(doc.Emit(), scenario_file_ + " with --set");
      } catch (const core::Error& e) {
        Rethrow("--set " + axis.key + "=" + value, e);
      }
    }
  }
}

// Every grid point (with the first seed): values the reader rejects together are the point's.
void SweepPlan::CheckPoints() {
  for (int64_t p = 0; p < PointCount(); ++p) {
    const SweepRun run = Run(p * static_cast<int64_t>(seeds_.size()));
    core::Scenario scenario;
    try {
      scenario = ReadScenarioCopy(ScenarioText(run), scenario_file_ + " with --set");
    } catch (const core::Error& e) {
      std::string what = "grid point " + std::to_string(p) + " (";
      const std::vector<std::string> keys = SettingKeys();
      for (std::size_t k = 0; k < keys.size(); ++k) {
        what += (k ? ", " : "") + keys[k] + "=" + run.values[k];
      }
      Rethrow(what + ")", e);
    }
    for (const core::PersonConfig& person : scenario.people) {
      if (std::find(people_.begin(), people_.end(), person.name) == people_.end()) {
        people_.push_back(person.name);
      }
    }
    has_expectations_ = has_expectations_ || scenario.expect_section.has_value();
  }
}

std::vector<int64_t> ShardRuns(int64_t run_count, int shard_index, int shard_count) {
  std::vector<int64_t> runs;
  for (int64_t k = shard_index; k < run_count; k += shard_count) runs.push_back(k);
  return runs;
}

}  // namespace tofir::eval
