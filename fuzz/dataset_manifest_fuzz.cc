// Harness: the manifest reader of `tofir dataset merge` (header, frame records, dataset files of
// DIR/manifest.json): the bytes are a shard's manifest.json, merged into a new folder.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "eval/dataset/dataset_writer.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using namespace tofir;
  const fuzz::ScratchFolder folder;
  folder.Write("shard/manifest.json", fuzz::AsText(data, size));
  try {
    eval::MergeDatasets({(folder.path() / "shard").string()}, (folder.path() / "merged").string());
  } catch (const core::Error&) {
  }
  return 0;
}
