#include "io/folders.h"

#include <filesystem>

namespace tofir::io {

bool IsEmptyFolder(const std::string& dir) {
  std::error_code ec;
  return std::filesystem::is_directory(dir, ec) && std::filesystem::is_empty(dir, ec);
}

}  // namespace tofir::io
