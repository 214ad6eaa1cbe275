// Small helpers shared by the tests: temporary folders and running programs.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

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

// The rows (header lines dropped) of the first Markdown table after the line `heading` in the
// repository file `doc` (e.g. "docs/scenario.md"); a message when the heading is missing.
std::string DocsTableAfter(const std::string& doc, const std::string& heading);

// A config schema's rows as docs/ writes them (core::ConfigKey: key, unit, default, allowed,
// meaning), to compare with DocsTableAfter.
template <typename Key>
std::string SchemaTableRows(const std::vector<Key>& schema) {
  std::string rows;
  for (const Key& k : schema) {
    rows += "| `" + k.key + "` | " + k.unit + " | " + k.default_value + " | " + k.allowed + " | " +
            k.meaning + " |\n";
  }
  return rows;
}

}  // namespace tofir::testing
