// Harness: the scenario reader from bytes, as `tofir validate`, `render`, `run` and `test` read a
// scenario before building anything (core::LoadScenarioString, then eval::CheckScenarioSections:
// the detector section, the rig and its sensor presets and overrides, the expectations). The
// world build that validate adds is the validate harness. The text is named as a file in
// assets/scenarios/ so relative prop paths resolve as they do for shipped scenarios.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "core/paths.h"
#include "core/scenario.h"
#include "eval/run/scenario_session.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using namespace tofir;
  static const std::string kFileName = core::AssetsDir() + "/scenarios/fuzz-input.yaml";
  try {
    const core::Scenario scenario =
        core::LoadScenarioString(std::string(fuzz::AsText(data, size)), kFileName);
    eval::CheckScenarioSections(scenario);
  } catch (const core::Error&) {
  }
  return 0;
}
