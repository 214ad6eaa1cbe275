// report.html of a sweep (docs/sweep.md "report.html"), self-contained (inline SVG, no network):
//  (a) a Euro NCAP-style grid of vehicle speed x visibility, each cell coloured by the
//      impact-speed band of its runs (eval/sweep/sweep_statistics.h), split by share when a cell
//      holds several runs; one grid per value of every other --set key;
//  (b) the range at the first confirmed track against visibility, the median and the 5-95 %
//      band over runs and people, one line per speed, with the required stopping distance
//      d_req(v) of each speed as a horizontal rule (detector/safety/collision_assessment.h);
//      one chart per detector when detector.pipeline is a --set key;
//  (c) the collision rate against visibility, one line per detector.
// A figure whose keys are not swept says which --set keys it needs. A run without a value (no
// confirmed track) is counted and shown as missing, never as 0.
#pragma once

#include <string>

#include "eval/sweep/csv_table.h"
#include "eval/sweep/sweep_plan.h"

namespace tofir::eval {

// Writes the report of `results` (the plan's results.csv, or a shard's part of it) to `path`
// atomically.
void WriteSweepReport(const SweepPlan& plan, const CsvTable& results, const std::string& path);

}  // namespace tofir::eval
