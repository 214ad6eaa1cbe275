// results.csv of a sweep (docs/sweep.md "results.csv"): one row per run, in run-index order,
// columns in a fixed order — run, each --set and --draw key, seed, tofir_version, every run
// metric of eval/testing/run_metrics.h, impact_speed_kmh, every person metric as
// metric[person], with expect: sections expect (pass | fail) and expect_failed (the failed
// criteria with actual and expected values), and error (why a run gave no events.json). A value
// a run does not have (no confirmed track, no warning) is an empty field, never 0.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/scenario.h"
#include "eval/sweep/csv_table.h"
#include "eval/sweep/sweep_plan.h"

namespace tofir::eval {

// The header of the plan's results.csv.
CsvRecord ResultColumns(const SweepPlan& plan);

// One run's row. `events` is its events.json, null when the run failed with `error`; `copy` is
// the run's scenario (its expect section and people).
CsvRecord ResultRow(const SweepPlan& plan, const SweepRun& run, const nlohmann::json* events,
                    const core::Scenario& copy, const std::string& error);

// The run index of a results row; core::Error naming `file` when it is not a whole number.
int64_t RowRunIndex(const CsvRecord& row, const std::string& file);

}  // namespace tofir::eval
