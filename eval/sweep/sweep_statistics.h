// The numbers of a sweep report (eval/sweep/sweep_report.h), computed from results.csv fields:
// percentiles, Euro NCAP's impact-speed bands, and fields read back as numbers.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace tofir::eval {

// The p-quantile (p in [0, 1]) of non-empty `values`, linear between order statistics: NumPy's
// default (method "linear", Hyndman & Fan 1996 definition 7).
double Percentile(std::vector<double> values, double p);

// Euro NCAP's bands of relative impact speed (AEB VRU assessment): 0, < 10, < 20, < 30 and
// >= 30 km/h, coloured green, yellow, orange, brown and red.
struct ImpactBand {
  const char* label;   // "0 km/h", "< 10 km/h", ...
  const char* colour;  // CSS colour
};
const std::vector<ImpactBand>& ImpactBands();
// The band index (0 to 4) of an impact speed in km/h.
int ImpactBandOf(double impact_kmh);

// A results.csv field as a number: "true" 1, "false" 0, a number itself; empty (no value) or
// anything else: none.
std::optional<double> FieldNumber(const std::string& field);

}  // namespace tofir::eval
