// A guard for OpenCV 4.6's FileStorage reader: it loops forever on some damaged base64 blocks
// (`!!binary |`, how tofir writes model matrices): a line that starts with a character outside
// the base64 alphabet, a block cut inside a group of four, a tag whose '|' is on the next line
// (found by fuzz/model_fuzz.cc; the inputs are in tests/data/fuzz/model/). The model readers
// check a file with this before handing it to OpenCV.
#pragma once

#include <string>

namespace tofir::detector {

// core::Error at the file's line and column when a `!!binary` tag is not followed by " |" and
// the end of its line, a line inside the block (indented deeper than the line that opens it)
// holds a character other than A-Z a-z 0-9 + / =, or the block is empty or not a multiple of
// four characters.
// `text` is the (inflated) content of the model file `path`.
void CheckBase64Blocks(const std::string& path, const std::string& text);

}  // namespace tofir::detector
