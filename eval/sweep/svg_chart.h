// A small chart as inline SVG for the sweep report (docs/sweep.md "report.html"): categories
// along x (the values of one grid key, evenly spaced), series of a median with a band (e.g. 5 to
// 95 %) at each category, and horizontal rules with labels. A category where a series has no
// value is drawn as an open cross on the x axis, not as 0.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace tofir::eval {

struct ChartValue {
  double median = 0;
  double lo = 0, hi = 0;  // the band; equal to median for a single value
};

struct ChartSeries {
  std::string label;
  std::vector<std::optional<ChartValue>> values;  // one per category; empty: no value
};

struct ChartRule {
  std::string label;
  double y = 0;
  int series = -1;  // drawn in that series' colour; -1: grey
};

struct CategoryChart {
  std::string x_label, y_label;
  std::vector<std::string> categories;
  std::vector<ChartSeries> series;
  std::vector<ChartRule> rules;
  std::optional<double> y_max;  // a fixed top of the y axis (1 for rates); else from the data
};

// The chart as an <svg> element (640 x 360 px), self-contained.
std::string CategoryChartSvg(const CategoryChart& chart);

// The colour of series i (a fixed palette, so the same series index has the same colour in
// every chart of a report).
const char* SeriesColour(int i);

}  // namespace tofir::eval
