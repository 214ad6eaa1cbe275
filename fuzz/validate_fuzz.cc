// Harness: all of `tofir validate` from bytes: the scenario reader and its section checks
// (eval::LoadScenarioOrDefault), then the session that builds the world, rig and ray scene. A
// world build takes seconds under the sanitizers, so this harness runs few inputs; the reader
// alone is fuzzed fast by the scenario harness. The text is named as a file in assets/scenarios/
// so relative prop paths resolve as they do for shipped scenarios.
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
    core::Scenario scenario =
        core::LoadScenarioString(std::string(fuzz::AsText(data, size)), kFileName);
    eval::CheckScenarioSections(scenario);
    const eval::ScenarioSession session(std::move(scenario));
  } catch (const core::Error&) {
  }
  return 0;
}
