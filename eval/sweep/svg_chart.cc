#include "eval/sweep/svg_chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/config_reader.h"
#include "core/markup.h"

namespace tofir::eval {
namespace {

constexpr double kWidth = 640, kHeight = 360;
constexpr double kLeft = 60, kRight = 150, kTop = 16, kBottom = 48;
constexpr double kPlotW = kWidth - kLeft - kRight, kPlotH = kHeight - kTop - kBottom;

std::string Num(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", v);
  return text;
}

// A step of 1, 2 or 5 times a power of ten giving about five ticks up to `top`.
double TickStep(double top) {
  const double raw = top / 5;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * power >= raw) return m * power;
  }
  return 10 * power;
}

double TopOf(const CategoryChart& chart) {
  if (chart.y_max) return *chart.y_max;
  double top = 0;
  for (const ChartSeries& s : chart.series) {
    for (const auto& v : s.values) {
      if (v) top = std::max(top, v->hi);
    }
  }
  for (const ChartRule& r : chart.rules) top = std::max(top, r.y);
  if (top <= 0) return 1;
  const double step = TickStep(top * 1.05);
  return std::ceil(top * 1.05 / step) * step;
}

class Canvas {
 public:
  Canvas(const CategoryChart& chart) : chart_(chart), top_(TopOf(chart)) {}
  double X(std::size_t category) const {
    return kLeft + (category + 0.5) * kPlotW / std::max<std::size_t>(1, chart_.categories.size());
  }
  double Y(double v) const { return kTop + kPlotH * (1 - std::clamp(v / top_, 0.0, 1.0)); }
  double top() const { return top_; }

 private:
  const CategoryChart& chart_;
  double top_;
};

std::string Text(double x, double y, const std::string& text, const char* anchor,
                 const std::string& extra = "") {
  return "<text x=\"" + Num(x) + "\" y=\"" + Num(y) + "\" text-anchor=\"" + anchor +
         "\" font-size=\"11\"" + extra + ">" + core::XmlEscape(text) + "</text>\n";
}

std::string Axes(const CategoryChart& chart, const Canvas& c) {
  std::string svg = "<rect x=\"" + Num(kLeft) + "\" y=\"" + Num(kTop) + "\" width=\"" +
                    Num(kPlotW) + "\" height=\"" + Num(kPlotH) +
                    "\" fill=\"none\" stroke=\"#444\"/>\n";
  const double step = TickStep(c.top());
  for (double v = 0; v <= c.top() + step * 1e-6; v += step) {
    svg += "<line x1=\"" + Num(kLeft) + "\" x2=\"" + Num(kLeft + kPlotW) + "\" y1=\"" +
           Num(c.Y(v)) + "\" y2=\"" + Num(c.Y(v)) + "\" stroke=\"#ddd\"/>\n";
    svg += Text(kLeft - 4, c.Y(v) + 4, core::FormatNumber(v), "end");
  }
  for (std::size_t i = 0; i < chart.categories.size(); ++i) {
    svg += Text(c.X(i), kTop + kPlotH + 14, chart.categories[i], "middle");
  }
  svg += Text(kLeft + kPlotW / 2, kHeight - 14, chart.x_label, "middle");
  svg += Text(14, kTop + kPlotH / 2, chart.y_label, "middle",
              " transform=\"rotate(-90 14 " + Num(kTop + kPlotH / 2) + ")\"");
  return svg;
}

// The band and the median line of each run of consecutive categories with values; open
// crosses on the x axis where there is none.
std::string Series(const ChartSeries& s, int index, int count, const Canvas& c) {
  const char* colour = SeriesColour(index);
  // Crosses of several series at one category side by side, not on top of each other.
  const double cross_dx = 8.0 * (index - (count - 1) / 2.0);
  std::string svg;
  std::vector<std::size_t> run;
  auto flush = [&] {
    if (run.empty()) return;
    std::string band, line;
    for (std::size_t i : run) band += Num(c.X(i)) + "," + Num(c.Y(s.values[i]->hi)) + " ";
    for (auto it = run.rbegin(); it != run.rend(); ++it) {
      band += Num(c.X(*it)) + "," + Num(c.Y(s.values[*it]->lo)) + " ";
    }
    for (std::size_t i : run) line += Num(c.X(i)) + "," + Num(c.Y(s.values[i]->median)) + " ";
    svg += "<polygon points=\"" + band + "\" fill=\"" + colour +
           "\" fill-opacity=\"0.18\" stroke=\"none\"/>\n";
    svg += "<polyline points=\"" + line + "\" fill=\"none\" stroke=\"" + colour +
           "\" stroke-width=\"2\"/>\n";
    run.clear();
  };
  for (std::size_t i = 0; i < s.values.size(); ++i) {
    if (s.values[i]) {
      run.push_back(i);
      svg += "<circle cx=\"" + Num(c.X(i)) + "\" cy=\"" + Num(c.Y(s.values[i]->median)) +
             "\" r=\"3\" fill=\"" + colour + "\"/>\n";
      continue;
    }
    flush();
    const double x = c.X(i) + cross_dx, y = kTop + kPlotH;
    svg += "<path class=\"no-value\" d=\"M" + Num(x - 5) + " " + Num(y - 5) + "L" + Num(x + 5) +
           " " + Num(y + 5) + "M" + Num(x - 5) + " " + Num(y + 5) + "L" + Num(x + 5) + " " +
           Num(y - 5) + "\" stroke=\"" + colour + "\" stroke-width=\"2\"><title>" +
           core::XmlEscape(s.label) + ": no value</title></path>\n";
  }
  flush();
  return svg;
}

std::string Rules(const CategoryChart& chart, const Canvas& c) {
  std::string svg;
  for (const ChartRule& r : chart.rules) {
    const char* colour = r.series >= 0 ? SeriesColour(r.series) : "#666";
    svg += "<line x1=\"" + Num(kLeft) + "\" x2=\"" + Num(kLeft + kPlotW) + "\" y1=\"" +
           Num(c.Y(r.y)) + "\" y2=\"" + Num(c.Y(r.y)) + "\" stroke=\"" + colour +
           "\" stroke-dasharray=\"6 4\" stroke-width=\"1.5\"/>\n";
    svg += Text(kLeft + kPlotW - 4, c.Y(r.y) - 3, r.label, "end",
                std::string(" fill=\"") + colour + "\"");
  }
  return svg;
}

std::string Legend(const CategoryChart& chart) {
  std::string svg;
  for (std::size_t i = 0; i < chart.series.size(); ++i) {
    const double y = kTop + 8 + 16 * i;
    svg += "<rect x=\"" + Num(kLeft + kPlotW + 10) + "\" y=\"" + Num(y - 8) +
           "\" width=\"10\" height=\"10\" fill=\"" + SeriesColour(static_cast<int>(i)) + "\"/>\n";
    svg += Text(kLeft + kPlotW + 24, y + 1, chart.series[i].label, "start");
  }
  return svg;
}

}  // namespace

const char* SeriesColour(int i) {
  static const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                   "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
  return kPalette[static_cast<std::size_t>(i) % (sizeof kPalette / sizeof *kPalette)];
}

std::string CategoryChartSvg(const CategoryChart& chart) {
  const Canvas canvas(chart);
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + Num(kWidth) +
                    "\" height=\"" + Num(kHeight) + "\" viewBox=\"0 0 " + Num(kWidth) + " " +
                    Num(kHeight) + "\" font-family=\"sans-serif\">\n";
  svg += Axes(chart, canvas);
  for (std::size_t i = 0; i < chart.series.size(); ++i) {
    svg +=
        Series(chart.series[i], static_cast<int>(i), static_cast<int>(chart.series.size()), canvas);
  }
  svg += Rules(chart, canvas);
  svg += Legend(chart);
  return svg + "</svg>\n";
}

}  // namespace tofir::eval
