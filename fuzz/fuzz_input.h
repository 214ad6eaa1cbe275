// What the libFuzzer harnesses (fuzz/*_fuzz.cc) share: readers that take a path get the fuzzer's
// bytes through a private scratch folder, removed when the harness returns, so runs do not see
// each other's files. Every harness calls the real reader and swallows core::Error only, so any
// other exception, a crash or a sanitizer report is what the fuzzer finds.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace tofir::fuzz {

// The input as text (YAML and JSON readers take it whole, NUL bytes included).
std::string_view AsText(const uint8_t* data, std::size_t size);

// A new empty folder under the system's temporary folder, removed with everything in it when
// this goes out of scope.
class ScratchFolder {
 public:
  ScratchFolder();
  ~ScratchFolder();
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;

  const std::filesystem::path& path() const { return path_; }
  // Writes `bytes` to `relative` below the folder (parent folders made); returns its path.
  std::string Write(const std::string& relative, std::string_view bytes) const;

 private:
  std::filesystem::path path_;
};

}  // namespace tofir::fuzz
