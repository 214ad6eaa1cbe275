// tofir_doc_tables: writes (--write) or checks (--check) the parameter tables of docs/ that are
// generated from the sensor parameter schemas (tests/tools/doc_tables.h).
//   cmake --build build --target tofir_doc_tables && build/tests/tofir_doc_tables --write
// An optional second argument is the repository root (default: this source tree).
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/tools/doc_tables.h"

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if ((mode != "--check" && mode != "--write") || argc > 3) {
    std::fprintf(stderr, "usage: %s --check|--write [REPOSITORY_ROOT]\n", argv[0]);
    return 2;
  }
  const std::filesystem::path root = argc > 2 ? argv[2] : TOFIR_SOURCE_DIR;
  try {
    std::vector<std::string> problems;
    for (const std::string& file : tofir::testing::DocTableFiles()) {
      const std::filesystem::path path = root / file;
      std::ifstream in(path, std::ios::binary);
      if (!in) {
        problems.push_back(file + ": cannot read " + path.string());
        continue;
      }
      std::stringstream text;
      text << in.rdbuf();
      std::vector<std::string> file_problems;
      const std::string out = tofir::testing::RegenerateDocTables(text.str(), file, &file_problems);
      if (out.find("<!-- parameter-table: ") == std::string::npos) {
        file_problems.push_back(file + ": has no generated parameter table");
      }
      if (mode == "--write" && out != text.str()) {
        std::ofstream(path, std::ios::binary) << out;
        std::printf("wrote %s\n", file.c_str());
      } else if (mode == "--check") {
        problems.insert(problems.end(), file_problems.begin(), file_problems.end());
      }
    }
    for (const std::string& p : problems) std::fprintf(stderr, "%s\n", p.c_str());
    if (!problems.empty()) {
      std::fprintf(stderr, "regenerate the tables with: %s\n",
                   tofir::testing::RegenerateDocTablesCommand().c_str());
      return 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tofir_doc_tables: %s\n", e.what());
    return 2;
  }
  return 0;
}
