// The reports' curve figures (ROC, precision-recall) with gnuplot: one line per CSV file, its
// first two columns over [0, 1] x [0, 1.02], the header row skipped.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace tofir::eval {

struct PlotCurve {
  std::string csv_path;
  std::string title;
};

struct CurvePlotStyle {
  std::string x_label, y_label;
  std::string key = "bottom right";  // gnuplot's `set key` position
  int width_px = 640, height_px = 480;
  bool steps = false;  // step lines (a ROC curve's points) instead of straight segments
  bool png = false;    // also <stem>.png
};

// Writes out/<stem>.gp and out/<stem>.svg; returns the SVG's text, "" when gnuplot fails.
std::string PlotCurves(const std::filesystem::path& out, const std::string& stem,
                       const std::vector<PlotCurve>& curves, const CurvePlotStyle& style);

}  // namespace tofir::eval
