#include "eval/report/curve_plot.h"

#include <cstdlib>
#include <fstream>

#include "io/atomic_file.h"

namespace tofir::eval {

std::string PlotCurves(const std::filesystem::path& out, const std::string& stem,
                       const std::vector<PlotCurve>& curves, const CurvePlotStyle& style) {
  const std::filesystem::path script = out / (stem + ".gp");
  const std::string size = std::to_string(style.width_px) + "," + std::to_string(style.height_px);
  std::ofstream gp(script);
  gp << "set terminal svg size " << size << " dynamic\nset output '"
     << (out / (stem + ".svg")).string() << "'\nset datafile separator ','\nset key " << style.key
     << "\nset xlabel '" << style.x_label << "'\nset ylabel '" << style.y_label
     << "'\nset xrange [0:1]\nset yrange [0:1.02]\nset grid\nplot ";
  for (std::size_t i = 0; i < curves.size(); ++i) {
    gp << (i ? ", " : "") << "'" << curves[i].csv_path << "' every ::1 using 1:2 with "
       << (style.steps ? "steps" : "lines") << " lw 2 title '" << curves[i].title << "'";
  }
  gp << "\n";
  if (style.png) {
    gp << "set terminal pngcairo size " << size << "\nset output '"
       << (out / (stem + ".png")).string() << "'\nreplot\n";
  }
  gp.close();
  if (std::system(("gnuplot '" + script.string() + "' 2>/dev/null").c_str()) != 0) return "";
  return io::ReadFileText((out / (stem + ".svg")).string());
}

}  // namespace tofir::eval
