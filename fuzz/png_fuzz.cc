// Harness: the checked PNG reader of `tofir view`, `train`, `eval-thermal` and `merge`
// (io/png_read.h) on a file holding the bytes: the header, then the 8-bit and the 16-bit grey
// decodes (each refuses the other's kind), with a pixel budget that keeps a run's memory small.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "fuzz/fuzz_input.h"
#include "io/png_read.h"

namespace {

// 1024 x 1024: large enough for every sensor image, small enough for -rss_limit_mb.
constexpr int64_t kFuzzMaxPixels = int64_t{1} << 20;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using namespace tofir;
  const fuzz::ScratchFolder folder;
  const std::string path = folder.Write("image.png", fuzz::AsText(data, size));
  try {
    io::ReadPngHeader(path);
  } catch (const core::Error&) {
    return 0;
  }
  for (const int bits : {8, 16}) {
    try {
      io::ReadGreyPng(path, bits, kFuzzMaxPixels);
    } catch (const core::Error&) {
    }
  }
  return 0;
}
