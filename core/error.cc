#include "core/error.h"

#include <cstdio>
#include <cstdlib>

#include "core/message_text.h"

namespace tofir::core {

std::string Location::ToString() const {
  if (!Known()) return "";
  std::string s = EscapeControlCharacters(file);
  if (line > 0) s += ":" + std::to_string(line);
  if (column > 0) s += ":" + std::to_string(column);
  return s;
}

// Control characters are escaped here, once for every error: an error is always one line.
Error::Error(const std::string& message)
    : std::runtime_error(EscapeControlCharacters(message)), message_(what()) {}

Error::Error(const Location& where, const std::string& message)
    : std::runtime_error((where.Known() ? where.ToString() + ": " : std::string()) +
                         EscapeControlCharacters(message)),
      where_(where),
      message_(EscapeControlCharacters(message)) {}

void CheckFailed(const char* condition, const char* file, int line) {
  // An invariant broke: this is a bug in tofir, not bad input. Abort so it is noticed.
  std::fprintf(stderr, "tofir internal error: %s:%d: check failed: %s\n", file, line, condition);
  std::abort();
}

}  // namespace tofir::core
