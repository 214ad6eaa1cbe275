// Harness: the dataset-spec reader of `tofir dataset` (eval::ReadDatasetSpec: a scenario or a
// spec with `base` and drawn keys), from bytes, named as a file in assets/datasets/ so the shipped
// specs' relative `base` paths resolve; then the world of the first seed is checked as the
// dataset command does before it writes anything.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/config_reader.h"
#include "core/error.h"
#include "core/paths.h"
#include "eval/dataset/dataset_spec.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using namespace tofir;
  static const std::string kFileName = core::AssetsDir() + "/datasets/fuzz-input.yaml";
  try {
    const std::string text(fuzz::AsText(data, size));
    const eval::DatasetSpec spec =
        eval::ReadDatasetSpec(core::ConfigNode::LoadString(text, kFileName), text);
    if (spec.is_spec) eval::CheckWorldVariant(spec, spec.world_seeds.front());
  } catch (const core::Error&) {
  }
  return 0;
}
