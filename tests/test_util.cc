#include "tests/test_util.h"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace tofir::testing {

int RunCommand(const std::string& command, std::string* output) {
  output->clear();
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return -1;
  std::array<char, 4096> buffer;
  std::size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) output->append(buffer.data(), n);
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string DocsTableAfter(const std::string& doc, const std::string& heading) {
  std::ifstream in(std::string(TOFIR_SOURCE_DIR_FOR_TESTS) + "/" + doc);
  std::stringstream text;
  text << in.rdbuf();
  const std::string all = text.str();
  const std::size_t at = all.find("\n" + heading + "\n");
  if (at == std::string::npos) return "heading not found: " + heading;
  std::istringstream lines(all.substr(at + heading.size() + 2));
  std::string line, rows;
  int header_lines = 0;
  bool in_table = false;
  while (std::getline(lines, line)) {
    if (line.rfind("|", 0) != 0) {
      if (in_table) break;
      continue;
    }
    in_table = true;
    if (header_lines < 2) {
      ++header_lines;
      continue;
    }
    rows += line + "\n";
  }
  return rows;
}

}  // namespace tofir::testing
