// `tofir sweep`: runs a grid over a scenario's keys and seeds as `tofir run` children and
// tabulates their outcomes; `tofir sweep merge` combines shard folders (docs/sweep.md).
#pragma once

#include "app/cli_common.h"

namespace tofir::app {

void AddSweepCommands(CLI::App& app, CommandTable& table);

}  // namespace tofir::app
