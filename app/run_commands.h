// `tofir run` and `tofir preview`: a whole scenario simulated with MuJoCo, its sensors rendered
// on the time line, events and previews written (eval/run/scenario_run.h, docs/cli.md).
#pragma once

#include <CLI/CLI.hpp>

#include "app/cli_common.h"

namespace tofir::app {

void AddRunCommands(CLI::App& app, CommandTable& table);

}  // namespace tofir::app
