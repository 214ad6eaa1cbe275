// A guard for OpenCV 4.6's FileStorage reader: it loops forever on a base64 block (`!!binary |`,
// how tofir writes model matrices) with a line that starts with a character outside the base64
// alphabet (found by fuzz/model_fuzz.cc; the input is in tests/data/fuzz/model/). The model
// readers check a file with this before handing it to OpenCV.
#pragma once

#include <string>

namespace tofir::detector {

// core::Error at the file's line and column when a line inside a `!!binary` block (indented
// deeper than the line that opens it) starts with a character other than A-Z a-z 0-9 + / =.
// Plain and gzip-compressed files alike; read as a stream, so memory stays small.
void CheckBase64Blocks(const std::string& path);

}  // namespace tofir::detector
