#include "eval/sweep/sweep_statistics.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "core/error.h"

namespace tofir::eval {

double Percentile(std::vector<double> values, double p) {
  TOFIR_CHECK(!values.empty() && p >= 0 && p <= 1);
  std::sort(values.begin(), values.end());
  const double position = p * static_cast<double>(values.size() - 1);
  const std::size_t below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  const double t = position - static_cast<double>(below);
  return values[below] + t * (values[above] - values[below]);
}

const std::vector<ImpactBand>& ImpactBands() {
  static const std::vector<ImpactBand> bands = {{"0 km/h", "#2e9e44"},
                                                {"< 10 km/h", "#f2d024"},
                                                {"< 20 km/h", "#f28c1c"},
                                                {"< 30 km/h", "#8b5a2b"},
                                                {">= 30 km/h", "#d7191c"}};
  return bands;
}

int ImpactBandOf(double impact_kmh) {
  if (impact_kmh <= 0) return 0;
  if (impact_kmh < 10) return 1;
  if (impact_kmh < 20) return 2;
  if (impact_kmh < 30) return 3;
  return 4;
}

std::optional<double> FieldNumber(const std::string& field) {
  if (field == "true") return 1.0;
  if (field == "false") return 0.0;
  if (field.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(field.c_str(), &end);
  if (*end != '\0' || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace tofir::eval
