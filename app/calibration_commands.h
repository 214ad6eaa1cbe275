// `tofir refine-calibration DATA --out calibration.yaml` (docs/cli.md, docs/calibration.md):
// the believed ToF -> thermal extrinsics of a dataset refined by aligning its ToF edges with its
// thermal edges.
#pragma once

#include <CLI/CLI.hpp>

#include "app/cli_common.h"

namespace tofir::app {

void AddCalibrationCommands(CLI::App& app, CommandTable& table);

}  // namespace tofir::app
