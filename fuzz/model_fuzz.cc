// Harness: the model file readers of the detectors on a file holding the bytes (gzip-compressed
// when they start with gzip's magic, as assets/models/*.yml.gz, else plain FileStorage YAML):
// the thermal ROI classifiers (detector::LoadClassifier, as `tofir run --detector thermal` and
// `eval-thermal` load them) and the range detector's segment and prism classifiers.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/error.h"
#include "detector/range/prism_classifier.h"
#include "detector/range/segment_classifier.h"
#include "detector/thermal/thermal_classifier.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using namespace tofir;
  const std::string_view bytes = fuzz::AsText(data, size);
  const bool gzip = bytes.substr(0, 2) == "\x1f\x8b";
  const fuzz::ScratchFolder folder;
  const std::string path = folder.Write(gzip ? "model.yml.gz" : "model.yml", bytes);
  try {
    detector::LoadClassifier(path);
  } catch (const core::Error&) {
  }
  try {
    detector::SegmentClassifier::Load(path);
  } catch (const core::Error&) {
  }
  try {
    detector::PrismClassifier::Load(path);
  } catch (const core::Error&) {
  }
  return 0;
}
