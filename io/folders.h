// Questions about output folders the commands ask before writing into them.
#pragma once

#include <string>

namespace tofir::io {

// `dir` is a folder with nothing in it (false when it is missing or not a folder).
bool IsEmptyFolder(const std::string& dir);

}  // namespace tofir::io
