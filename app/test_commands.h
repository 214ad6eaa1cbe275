// `tofir test`: runs scenarios with `expect:` sections headless and judges them
// (docs/testing.md).
#pragma once

#include "app/cli_common.h"

namespace tofir::app {

void AddTestCommands(CLI::App& app, CommandTable& table);

}  // namespace tofir::app
