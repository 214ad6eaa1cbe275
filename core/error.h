// One error policy for tofir (STYLE.md): user and input errors throw core::Error, which may
// carry the file location of the offending input; the CLI prints it in one line and exits 2.
// Programmer invariants use TOFIR_CHECK, which stays on in release builds.
#pragma once

#include <stdexcept>
#include <string>

namespace tofir::core {

// A place in an input file. line and column are 1-based; 0 means unknown.
struct Location {
  std::string file;
  int line = 0;
  int column = 0;

  bool Known() const { return !file.empty(); }
  // "file:line:col", or "" when unknown.
  std::string ToString() const;
};

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message);
  Error(const Location& where, const std::string& message);

  const Location& where() const { return where_; }
  // The message without the location prefix.
  const std::string& message() const { return message_; }

 private:
  Location where_;
  std::string message_;
};

[[noreturn]] void CheckFailed(const char* condition, const char* file, int line);

}  // namespace tofir::core

#define TOFIR_CHECK(cond)                                               \
  do {                                                                  \
    if (!(cond)) ::tofir::core::CheckFailed(#cond, __FILE__, __LINE__); \
  } while (false)
