// frames/NNNNNN/detections.json (docs/closed_loop.md "Outputs"), format version 1: what the
// loop saw and decided in one time-line frame.
#pragma once

#include <nlohmann/json.hpp>

#include "loop/closed_loop.h"

namespace tofir::loop {

constexpr int kDetectionsFormatVersion = 1;

// The step as JSON; `alert_raised` is the level handed to the vehicle (none below awareness).
nlohmann::json StepJson(const LoopStep& step, detector::PipelineKind pipeline);

}  // namespace tofir::loop
