#include "core/input_file.h"

#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace tofir::core {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void Fail(const std::string& path, const std::string& message) {
  throw Error(Location{path, 0, 0}, message);
}

// "16 MiB" for a whole number of MiB, else the bytes.
std::string SizeText(uint64_t bytes) {
  constexpr uint64_t kMiB = uint64_t{1} << 20;
  return bytes % kMiB == 0 ? std::to_string(bytes / kMiB) + " MiB" : std::to_string(bytes) + " B";
}

// The size of `path` when it is a regular file within the limit; an error otherwise.
uint64_t CheckedSize(const std::string& path, uint64_t max_bytes) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) Fail(path, "cannot open file");
  if (fs::is_directory(status)) Fail(path, "is a folder, not a file");
  if (!fs::is_regular_file(status)) {
    Fail(path, "is not a regular file (a FIFO, device or socket is not read)");
  }
  const uint64_t size = fs::file_size(path, ec);
  if (ec) Fail(path, "cannot open file: " + ec.message());
  if (size > max_bytes) {
    Fail(path, "is " + std::to_string(size) + " bytes, more than the limit of " +
                   std::to_string(max_bytes) + " (" + SizeText(max_bytes) + ")");
  }
  return size;
}

}  // namespace

std::string ReadInputFile(const std::string& path, uint64_t max_bytes) {
  if (path.empty()) throw Error("an input file path is empty");
  const uint64_t size = CheckedSize(path, max_bytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, "cannot open file");
  // Read at most one byte past the checked size: a file that grows meanwhile is refused.
  std::string text(size + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) Fail(path, "cannot read file");
  const auto got = static_cast<uint64_t>(in.gcount());
  if (got > size) Fail(path, "grew while it was read");
  text.resize(got);
  return text;
}

}  // namespace tofir::core
