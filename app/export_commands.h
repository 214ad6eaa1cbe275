// `tofir export-mcap` (docs/cli.md, docs/ros.md).
#pragma once

#include <CLI/CLI.hpp>

#include "app/cli_common.h"

namespace tofir::app {

void AddExportCommands(CLI::App& app, CommandTable& table);

}  // namespace tofir::app
