// Small helpers shared by the tests: temporary folders and running programs.
#pragma once

#include <filesystem>
#include <string>

namespace tofir::testing {

// A fresh empty folder under the build tree, removed and recreated on each call.
inline std::filesystem::path TempDir(const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(TOFIR_TEST_BINARY_DIR) / "test_tmp" / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

// Runs a shell command; returns its exit status, with its stdout+stderr in *output.
int RunCommand(const std::string& command, std::string* output);

}  // namespace tofir::testing
