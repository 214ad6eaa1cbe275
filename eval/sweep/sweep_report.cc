#include "eval/sweep/sweep_report.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <optional>
#include <regex>
#include <utility>
#include <vector>

#include "core/markup.h"
#include "detector/safety/collision_assessment.h"
#include "eval/report/report_html.h"
#include "eval/sweep/svg_chart.h"
#include "eval/sweep/sweep_statistics.h"
#include "loop/loop_config.h"

namespace tofir::eval {
namespace {

constexpr const char* kSpeedKey = "vehicle.speed_mps";
constexpr const char* kDetectorKey = "detector.pipeline";
constexpr double kKmhPerMps = 3.6;

// The axes the figures use (indices into plan.axes(); -1 when not swept).
struct FigureAxes {
  int speed = -1, visibility = -1, detector = -1;
};

FigureAxes FindFigureAxes(const SweepPlan& plan) {
  static const std::regex kVisibility(R"(media\[\d+\]\.visibility_m)");
  FigureAxes f;
  for (std::size_t i = 0; i < plan.axes().size(); ++i) {
    const std::string& key = plan.axes()[i].key;
    const int a = static_cast<int>(i);
    if (key == kSpeedKey) f.speed = a;
    if (key == kDetectorKey) f.detector = a;
    if (f.visibility < 0 && std::regex_match(key, kVisibility)) f.visibility = a;
  }
  return f;
}

std::string Fixed(double v, int digits) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

// (column, value) pairs a row must match.
using Filter = std::vector<std::pair<std::string, std::string>>;

class Results {
 public:
  explicit Results(const CsvTable& table) : table_(table) {}
  const std::string& Field(const CsvRecord& row, const std::string& column) const {
    static const std::string kNone;
    const int c = table_.Column(column);
    return c < 0 ? kNone : row[static_cast<std::size_t>(c)];
  }
  bool Failed(const CsvRecord& row) const { return !Field(row, "error").empty(); }
  std::vector<const CsvRecord*> Where(const Filter& filter) const {
    std::vector<const CsvRecord*> rows;
    for (const CsvRecord& row : table_.rows) {
      bool match = true;
      for (const auto& [column, value] : filter) match = match && Field(row, column) == value;
      if (match) rows.push_back(&row);
    }
    return rows;
  }
  std::size_t size() const { return table_.rows.size(); }

 private:
  const CsvTable& table_;
};

// Every combination of the values of the axes not in `used` (one empty filter when none).
std::vector<Filter> OtherCombinations(const SweepPlan& plan, const std::vector<int>& used) {
  std::vector<Filter> combos = {{}};
  for (std::size_t a = 0; a < plan.axes().size(); ++a) {
    if (std::find(used.begin(), used.end(), static_cast<int>(a)) != used.end()) continue;
    std::vector<Filter> next;
    for (const Filter& f : combos) {
      for (const std::string& v : plan.axes()[a].values) {
        Filter g = f;
        g.emplace_back(plan.axes()[a].key, v);
        next.push_back(g);
      }
    }
    combos = next;
  }
  return combos;
}

std::string Describe(const Filter& filter) {
  std::string text;
  for (const auto& [key, value] : filter) text += (text.empty() ? "" : ", ") + key + " = " + value;
  return text;
}

std::string SpeedLabel(const std::string& value) {
  const std::optional<double> v = FieldNumber(value);
  return value + " m/s" + (v ? " (" + Fixed(*v * kKmhPerMps, 1) + " km/h)" : "");
}

// ---- (a) the impact-speed grid ----

struct CellRuns {
  int runs = 0, failed = 0, no_value = 0;
  std::array<int, 5> bands{};
  std::vector<double> impacts_kmh;
  int Banded() const { return runs - failed - no_value; }
};

CellRuns CountCell(const Results& results, const Filter& filter) {
  CellRuns cell;
  for (const CsvRecord* row : results.Where(filter)) {
    ++cell.runs;
    if (results.Failed(*row)) {
      ++cell.failed;
      continue;
    }
    const std::optional<double> kmh = FieldNumber(results.Field(*row, "impact_speed_kmh"));
    if (!kmh) {
      ++cell.no_value;
      continue;
    }
    ++cell.bands[static_cast<std::size_t>(ImpactBandOf(*kmh))];
    cell.impacts_kmh.push_back(*kmh);
  }
  return cell;
}

std::string CellText(double x, double y, const std::string& text, int size) {
  return "<text x=\"" + Fixed(x, 1) + "\" y=\"" + Fixed(y, 1) +
         "\" text-anchor=\"middle\" font-size=\"" + std::to_string(size) + "\">" +
         core::XmlEscape(text) + "</text>\n";
}

// One cell: the bands' shares as stacked colours, the median impact speed, the shares.
std::string CellSvg(const CellRuns& cell, double x, double y, double w, double h,
                    const std::string& speed, const std::string& visibility) {
  std::string bands, shares;
  for (std::size_t b = 0; b < cell.bands.size(); ++b) {
    bands += (b ? "," : "") + std::to_string(cell.bands[b]);
    if (cell.bands[b] == 0) continue;
    shares += (shares.empty() ? "" : " · ") + std::to_string(100 * cell.bands[b] / cell.Banded()) +
              "% " + ImpactBands()[b].label;
  }
  std::string svg = "<g class=\"cell\" data-speed=\"" + core::XmlEscape(speed) +
                    "\" data-visibility=\"" + core::XmlEscape(visibility) + "\" data-runs=\"" +
                    std::to_string(cell.runs) + "\" data-bands=\"" + bands + "\">";
  std::string title = std::to_string(cell.runs) + " run(s)";
  if (!shares.empty()) title += ": " + shares;
  if (cell.failed) title += "; " + std::to_string(cell.failed) + " failed";
  if (cell.no_value) title += "; " + std::to_string(cell.no_value) + " without an impact speed";
  svg += "<title>" + core::XmlEscape(title) + "</title>";
  double left = x;
  for (std::size_t b = 0; b < cell.bands.size() && cell.Banded() > 0; ++b) {
    const double width = w * cell.bands[b] / cell.Banded();
    if (width <= 0) continue;
    svg += "<rect x=\"" + Fixed(left, 1) + "\" y=\"" + Fixed(y, 1) + "\" width=\"" +
           Fixed(width, 1) + "\" height=\"" + Fixed(h, 1) + "\" fill=\"" + ImpactBands()[b].colour +
           "\"/>";
    left += width;
  }
  if (cell.Banded() == 0) {
    svg += "<rect x=\"" + Fixed(x, 1) + "\" y=\"" + Fixed(y, 1) + "\" width=\"" + Fixed(w, 1) +
           "\" height=\"" + Fixed(h, 1) + "\" fill=\"#d0d0d0\"/>";
    const std::string why = cell.runs == 0 ? "not run" : cell.failed ? "run failed" : "no value";
    return svg + CellText(x + w / 2, y + h / 2 + 4, why, 11) + "</g>\n";
  }
  const std::string median = Fixed(Percentile(cell.impacts_kmh, 0.5), 1) + " km/h";
  if (cell.Banded() == 1) return svg + CellText(x + w / 2, y + h / 2 + 4, median, 12) + "</g>\n";
  svg += CellText(x + w / 2, y + h / 2 - 2, median, 12);
  svg += CellText(x + w / 2, y + h / 2 + 12, "median of " + std::to_string(cell.Banded()), 10);
  return svg + "</g>\n";
}

std::string ImpactGridSvg(const SweepPlan& plan, const FigureAxes& f, const Results& results,
                          const Filter& others) {
  const SweepAxis& speeds = plan.axes()[static_cast<std::size_t>(f.speed)];
  const SweepAxis& visibilities = plan.axes()[static_cast<std::size_t>(f.visibility)];
  constexpr double kLabelW = 140, kCellW = 110, kCellH = 44, kHeaderH = 36, kLegendH = 34;
  constexpr double kLegendItemW = 100;  // the five bands' legend fits below a narrow grid too
  const double width = std::max(kLabelW + kCellW * visibilities.values.size() + 10,
                                10 + kLegendItemW * ImpactBands().size());
  const double height = kHeaderH + kCellH * speeds.values.size() + kLegendH;
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + Fixed(width, 0) +
                    "\" height=\"" + Fixed(height, 0) + "\" font-family=\"sans-serif\">\n";
  svg += CellText(kLabelW + kCellW * visibilities.values.size() / 2, 12, visibilities.key + " (m)",
                  11);
  for (std::size_t c = 0; c < visibilities.values.size(); ++c) {
    svg += CellText(kLabelW + kCellW * (c + 0.5), kHeaderH - 8, visibilities.values[c] + " m", 11);
  }
  for (std::size_t r = 0; r < speeds.values.size(); ++r) {
    const double y = kHeaderH + kCellH * r;
    svg += "<text x=\"" + Fixed(kLabelW - 6, 1) + "\" y=\"" + Fixed(y + kCellH / 2 + 4, 1) +
           "\" text-anchor=\"end\" font-size=\"11\">" +
           core::XmlEscape(SpeedLabel(speeds.values[r])) + "</text>\n";
    for (std::size_t c = 0; c < visibilities.values.size(); ++c) {
      Filter filter = others;
      filter.emplace_back(speeds.key, speeds.values[r]);
      filter.emplace_back(visibilities.key, visibilities.values[c]);
      svg += CellSvg(CountCell(results, filter), kLabelW + kCellW * c, y, kCellW - 2, kCellH - 2,
                     speeds.values[r], visibilities.values[c]);
    }
  }
  const double legend_y = kHeaderH + kCellH * speeds.values.size() + 12;
  for (std::size_t b = 0; b < ImpactBands().size(); ++b) {
    const double x = 10 + kLegendItemW * b;
    svg += "<rect x=\"" + Fixed(x, 0) + "\" y=\"" + Fixed(legend_y, 0) +
           "\" width=\"12\" height=\"12\" fill=\"" + ImpactBands()[b].colour + "\"/>";
    svg += "<text x=\"" + Fixed(x + 16, 0) + "\" y=\"" + Fixed(legend_y + 10, 0) +
           "\" font-size=\"11\">" + core::XmlEscape(ImpactBands()[b].label) + "</text>\n";
  }
  return svg + "</svg>\n";
}

void AddImpactGrids(const SweepPlan& plan, const FigureAxes& f, const Results& results,
                    HtmlReport* page) {
  page->Heading("Impact speed: vehicle speed × visibility (Euro NCAP bands)");
  if (f.speed < 0 || f.visibility < 0) {
    page->Paragraph(
        std::string("This grid needs ") + (f.speed < 0 ? "--set vehicle.speed_mps=..." : "") +
        (f.speed < 0 && f.visibility < 0 ? " and " : "") +
        (f.visibility < 0 ? "--set media[i].visibility_m=..." : "") + " among the sweep's keys.");
    return;
  }
  page->Paragraph(
      "Each cell is coloured by the band of the vehicle's speed at the first contact with a "
      "person (impact_speed_kmh; 0 without contact); a cell of several runs (repeats, draws) is "
      "split by the share of its runs in each band and shows their median. Grey: the run failed "
      "or has no impact speed.");
  for (const Filter& others : OtherCombinations(plan, {f.speed, f.visibility})) {
    page->Svg(ImpactGridSvg(plan, f, results, others),
              others.empty() ? "all runs" : Describe(others));
  }
}

// ---- (b) range at the first confirmed track, with d_req ----

struct RequiredDistance {
  double distance_m = 0;
  std::string terms;  // the values it was computed from
};

// d_req of the grid point's scenario with speed value `speed` (the first such point), or none
// without a vehicle.
std::optional<RequiredDistance> RequiredDistanceAt(const SweepPlan& plan, int speed_axis,
                                                   const std::string& speed) {
  const int64_t seeds = static_cast<int64_t>(plan.seeds().size());
  SweepRun run = plan.Run(0);
  for (int64_t p = 0; p < plan.PointCount() && speed_axis >= 0; ++p) {
    run = plan.Run(p * seeds);
    if (run.values[static_cast<std::size_t>(speed_axis)] == speed) break;
  }
  const core::Scenario s = ReadScenarioCopy(plan.ScenarioText(run), plan.scenario_file());
  if (!s.vehicle) return std::nullopt;
  const loop::LoopConfig loop = loop::ReadLoopConfig(s);
  detector::SafetyConfig safety = loop.safety;
  safety.driver_reaction_s = s.vehicle->reaction_s;
  safety.brake_decel_mps2 = s.vehicle->brake_decel_mps2;
  if (loop.latency_s) safety.detect_latency_s = *loop.latency_s;
  const bool intervention = loop::ParseResponse(loop.response) == loop::Response::kIntervention;
  RequiredDistance d;
  d.distance_m = intervention ? detector::InterventionDistance(safety, s.vehicle->speed_mps)
                              : detector::WarningDistance(safety, s.vehicle->speed_mps);
  d.terms = "v " + core::FormatNumber(s.vehicle->speed_mps) + " m/s, t_detect " +
            core::FormatNumber(safety.detect_latency_s) + " s" +
            (loop.latency_s ? "" : " (the default: detector.latency_s is measured)") +
            ", t_decide " + core::FormatNumber(safety.decide_latency_s) + " s, " +
            (intervention ? "t_actuate " + core::FormatNumber(safety.actuate_latency_s)
                          : "driver reaction " + core::FormatNumber(safety.driver_reaction_s)) +
            " s, a " + core::FormatNumber(safety.brake_decel_mps2) + " m/s², D0 " +
            core::FormatNumber(safety.safety_distance_m) + " m";
  return d;
}

struct RangeCell {
  std::vector<double> ranges_m;
  int people_runs = 0;  // person x run pairs of runs that did not fail
};

RangeCell CollectRanges(const SweepPlan& plan, const Results& results, const Filter& filter) {
  RangeCell cell;
  for (const CsvRecord* row : results.Where(filter)) {
    if (results.Failed(*row)) continue;
    for (const std::string& person : plan.people()) {
      ++cell.people_runs;
      const std::optional<double> r =
          FieldNumber(results.Field(*row, "range_at_confirmed_track_m[" + person + "]"));
      if (r) cell.ranges_m.push_back(*r);
    }
  }
  return cell;
}

std::string RangeCellText(const RangeCell& cell) {
  const int missing = cell.people_runs - static_cast<int>(cell.ranges_m.size());
  const std::string none =
      std::to_string(missing) + " of " + std::to_string(cell.people_runs) + " no confirmed track";
  if (cell.ranges_m.empty()) return cell.people_runs ? "— (" + none + ")" : "— (no runs)";
  std::string text = Fixed(Percentile(cell.ranges_m, 0.5), 1) + " m [" +
                     Fixed(Percentile(cell.ranges_m, 0.05), 1) + ", " +
                     Fixed(Percentile(cell.ranges_m, 0.95), 1) + "]";
  return missing ? text + " (" + none + ")" : text;
}

// Whether every person of every run was tracked at d_req or farther at the 5 % quantile.
bool SafeAt(const RangeCell& cell, double d_req_m) {
  return !cell.ranges_m.empty() && static_cast<int>(cell.ranges_m.size()) == cell.people_runs &&
         Percentile(cell.ranges_m, 0.05) >= d_req_m;
}

// One speed's line of the range chart: its values per visibility, its row of the table, and
// whether it was confirmed in time at each visibility.
struct SpeedRanges {
  ChartSeries series;
  std::vector<std::string> row;
  std::vector<bool> in_time;
  std::optional<RequiredDistance> d_req;
};

SpeedRanges RangesAtSpeed(const SweepPlan& plan, const FigureAxes& f, const Results& results,
                          const Filter& detector, const std::string& speed) {
  const SweepAxis& visibilities = plan.axes()[static_cast<std::size_t>(f.visibility)];
  SpeedRanges s;
  s.d_req = RequiredDistanceAt(plan, f.speed, speed);
  s.series.label = speed.empty() ? "scenario speed" : speed + " m/s";
  s.row = {s.series.label};
  for (const std::string& visibility : visibilities.values) {
    Filter filter = detector;
    if (f.speed >= 0) filter.emplace_back(kSpeedKey, speed);
    filter.emplace_back(visibilities.key, visibility);
    const RangeCell cell = CollectRanges(plan, results, filter);
    if (cell.ranges_m.empty()) {
      s.series.values.emplace_back();
    } else {
      s.series.values.push_back(ChartValue{Percentile(cell.ranges_m, 0.5),
                                           Percentile(cell.ranges_m, 0.05),
                                           Percentile(cell.ranges_m, 0.95)});
    }
    s.row.push_back(RangeCellText(cell));
    s.in_time.push_back(s.d_req && SafeAt(cell, s.d_req->distance_m));
  }
  s.row.push_back(s.d_req ? Fixed(s.d_req->distance_m, 2) + " m" : "no vehicle");
  return s;
}

void AddRangeChart(const SweepPlan& plan, const FigureAxes& f, const Results& results,
                   const Filter& detector, HtmlReport* page) {
  const SweepAxis& visibilities = plan.axes()[static_cast<std::size_t>(f.visibility)];
  const std::vector<std::string> speeds =
      f.speed >= 0 ? plan.axes()[static_cast<std::size_t>(f.speed)].values
                   : std::vector<std::string>{""};
  CategoryChart chart;
  chart.x_label = visibilities.key + " (m)";
  chart.y_label = "range at first confirmed track (m)";
  chart.categories = visibilities.values;
  std::vector<std::string> header = {"speed"}, terms;
  for (const std::string& v : visibilities.values) header.push_back(v + " m");
  header.push_back("d_req");
  std::vector<std::vector<std::string>> rows;
  std::vector<SpeedRanges> lines;
  for (std::size_t i = 0; i < speeds.size(); ++i) {
    lines.push_back(RangesAtSpeed(plan, f, results, detector, speeds[i]));
    const SpeedRanges& s = lines.back();
    if (s.d_req) {
      chart.rules.push_back(
          {"d_req(" + s.series.label + ") " + Fixed(s.d_req->distance_m, 1) + " m",
           s.d_req->distance_m, static_cast<int>(i)});
      terms.push_back(s.series.label + ": " + s.d_req->terms);
    }
    chart.series.push_back(s.series);
    rows.push_back(s.row);
  }
  // The highest speed up to which every swept speed was confirmed in time (in --set order).
  std::vector<std::string> in_time = {"highest speed confirmed in time"};
  for (std::size_t c = 0; c < visibilities.values.size(); ++c) {
    std::string highest = "none";
    for (std::size_t i = 0; i < lines.size() && lines[i].in_time[c]; ++i) {
      highest = lines[i].series.label;
    }
    in_time.push_back(highest);
  }
  in_time.push_back("");
  rows.push_back(in_time);
  const std::string what = detector.empty() ? "" : Describe(detector) + ": ";
  page->Svg(CategoryChartSvg(chart),
            what +
                "median and 5–95 % band over runs and people; dashed: d_req per speed; × on "
                "the axis: no confirmed track in any run");
  page->Table(header, rows);
  for (const std::string& t : terms) page->Paragraph("d_req at " + t);
}

void AddRangeCharts(const SweepPlan& plan, const FigureAxes& f, const Results& results,
                    HtmlReport* page) {
  page->Heading("Range at the first confirmed track vs visibility");
  if (f.visibility < 0) {
    page->Paragraph("This chart needs --set media[i].visibility_m=... among the sweep's keys.");
    return;
  }
  page->Paragraph(
      "Each cell: median [5 %, 95 %] of range_at_confirmed_track_m over the runs and people, "
      "with the count of person-runs without a confirmed track (missing, not 0); pooled over "
      "the keys not shown. d_req(v) = v (t_detect + t_decide + t_respond) + v² / (2a) + D0 "
      "(docs/closed_loop.md \"Collision assessment\"), t_respond the automatic brakes' "
      "t_actuate or, with response: warning, the driver's reaction. The range is the rig's "
      "horizontal distance to the person, d_req the vehicle's travel to a stop plus D0. "
      "Highest speed confirmed in time: the highest swept speed up to which every speed, in "
      "--set order, had every person of every run confirmed with the 5 % range at or above "
      "d_req — a detection criterion alone; the impact grid shows what the loop made of it.");
  std::vector<Filter> detectors = {{}};
  if (f.detector >= 0) {
    detectors.clear();
    for (const std::string& d : plan.axes()[static_cast<std::size_t>(f.detector)].values) {
      detectors.push_back({{kDetectorKey, d}});
    }
  }
  for (const Filter& d : detectors) AddRangeChart(plan, f, results, d, page);
}

// ---- (c) collision rate per detector ----

// The detector of every run when detector.pipeline is not a --set key.
std::string FixedPipeline(const SweepPlan& plan) {
  if (!plan.detector().empty()) return plan.detector();
  return loop::ReadLoopConfig(ReadScenarioCopy(plan.scenario_text(), plan.scenario_file()))
      .pipeline;
}

void AddCollisionChart(const SweepPlan& plan, const FigureAxes& f, const Results& results,
                       HtmlReport* page) {
  page->Heading("Collision rate vs visibility");
  if (f.visibility < 0) {
    page->Paragraph("This chart needs --set media[i].visibility_m=... among the sweep's keys.");
    return;
  }
  const SweepAxis& visibilities = plan.axes()[static_cast<std::size_t>(f.visibility)];
  const std::vector<std::string> detectors =
      f.detector >= 0 ? plan.axes()[static_cast<std::size_t>(f.detector)].values
                      : std::vector<std::string>{""};
  CategoryChart chart;
  chart.x_label = visibilities.key + " (m)";
  chart.y_label = "collision rate";
  chart.categories = visibilities.values;
  chart.y_max = 1.0;
  std::vector<std::string> header = {"detector"};
  for (const std::string& v : visibilities.values) header.push_back(v + " m");
  std::vector<std::vector<std::string>> rows;
  for (const std::string& detector : detectors) {
    ChartSeries series;
    series.label = detector.empty() ? FixedPipeline(plan) : detector;
    std::vector<std::string> row = {series.label};
    for (const std::string& v : visibilities.values) {
      Filter filter = {{visibilities.key, v}};
      if (!detector.empty()) filter.emplace_back(kDetectorKey, detector);
      int n = 0, hits = 0;
      for (const CsvRecord* r : results.Where(filter)) {
        const std::optional<double> c = FieldNumber(results.Field(*r, "collision"));
        if (!c || results.Failed(*r)) continue;
        ++n;
        hits += *c != 0;
      }
      if (n == 0) {
        series.values.emplace_back();
        row.push_back("— (no runs)");
        continue;
      }
      const double rate = static_cast<double>(hits) / n;
      series.values.push_back(ChartValue{rate, rate, rate});
      row.push_back(std::to_string(hits) + " of " + std::to_string(n));
    }
    chart.series.push_back(series);
    rows.push_back(row);
  }
  page->Svg(CategoryChartSvg(chart),
            "share of runs with a collision, pooled over the other keys (failed runs left out)");
  page->Table(header, rows);
}

void AddSummary(const SweepPlan& plan, const Results& results, HtmlReport* page) {
  int failed = 0, passed = 0, judged = 0;
  for (const CsvRecord* r : results.Where({})) {
    failed += results.Failed(*r);
    const std::string& verdict = results.Field(*r, "expect");
    judged += !verdict.empty();
    passed += verdict == "pass";
  }
  std::string text = plan.scenario_file() + ": " + std::to_string(results.size()) + " of " +
                     std::to_string(plan.RunCount()) + " runs in this table, " +
                     std::to_string(failed) + " failed";
  if (judged)
    text += "; expect: " + std::to_string(passed) + " of " + std::to_string(judged) + " passed";
  page->Paragraph(text + ".");
  std::vector<std::vector<std::string>> rows;
  for (const SweepAxis& a : plan.axes())
    rows.push_back({"--set", a.key, core::JoinWords(a.values, ", ")});
  for (const SweepDraw& d : plan.draws()) {
    rows.push_back(
        {"--draw", d.key,
         d.text.substr(d.key.size() + 1) + " (" + std::to_string(plan.draw_count()) + " draws)"});
  }
  std::vector<std::string> seeds;
  for (uint64_t s : plan.seeds()) seeds.push_back(std::to_string(s));
  rows.push_back({"seeds", "seed", core::JoinWords(seeds, ", ")});
  if (!plan.detector().empty()) rows.push_back({"--detector", kDetectorKey, plan.detector()});
  page->Table({"option", "key", "values"}, rows);
}

}  // namespace

void WriteSweepReport(const SweepPlan& plan, const CsvTable& table, const std::string& path) {
  const Results results(table);
  const FigureAxes f = FindFigureAxes(plan);
  HtmlReport page("tofir sweep: " + plan.scenario_file());
  AddSummary(plan, results, &page);
  AddImpactGrids(plan, f, results, &page);
  AddRangeCharts(plan, f, results, &page);
  AddCollisionChart(plan, f, results, &page);
  page.Write(path);
}

}  // namespace tofir::eval
