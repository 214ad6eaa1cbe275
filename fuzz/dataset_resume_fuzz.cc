// Harness: the readers of `tofir dataset --resume`: the bytes up to the first NUL are the run's
// .tofir-run/header.json, the rest (when there is a NUL) its record of frame 0
// (.tofir-run/records/000000.json). The run resumed is one frame of assets/scenarios/wall_2m.yaml,
// so a header that matches it (the seeds hold one) gets its records read, and the frame is
// rendered when no record holds it.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/error.h"
#include "core/paths.h"
#include "eval/dataset/dataset_writer.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using namespace tofir;
  const std::string_view bytes = fuzz::AsText(data, size);
  const std::size_t nul = bytes.find('\0');
  const fuzz::ScratchFolder folder;
  folder.Write("out/.tofir-run/header.json", bytes.substr(0, nul));
  if (nul != std::string_view::npos) {
    folder.Write("out/.tofir-run/records/000000.json", bytes.substr(nul + 1));
  }
  eval::DatasetOptions options;
  options.source = core::AssetPath("scenarios/wall_2m.yaml");
  options.frames = 1;
  options.out = (folder.path() / "out").string();
  options.resume = true;
  options.threads = 1;
  options.progress = nullptr;
  try {
    eval::WriteDataset(options);
  } catch (const core::Error&) {
  }
  return 0;
}
