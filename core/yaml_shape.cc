#include "core/yaml_shape.h"

#include <string_view>

#include "core/error.h"

namespace tofir::core {

void CheckYamlShape(const std::string& text, const std::string& file) {
  int depth = 0, line = 1, column = 0;
  int64_t scalars = 0;
  char quote = 0, previous = '\n';
  bool comment = false, opened = false;  // opened: `previous` began a flow collection
  for (std::size_t i = 0; i < text.size(); previous = text[i], ++i) {
    const char c = text[i];
    ++column;
    if (c == '\n') {
      ++line;
      column = 0;
      comment = false;
      continue;
    }
    if (comment) continue;
    // A quote, a bracket or a word begins a token only at the start of a line, after a
    // separator or after an opening bracket; elsewhere it is part of a plain scalar (x[1], don't).
    const bool token_start =
        opened || std::string_view("\n \t,:").find(previous) != std::string_view::npos;
    opened = false;
    if (quote != 0) {
      if (c == '\\' && quote == '"') {
        ++i;  // an escaped character
        ++column;
      } else if (c == quote) {
        quote = 0;
      }
      continue;
    }
    if (c == '#' && (previous == ' ' || previous == '\t' || previous == '\n')) {
      comment = true;
    } else if ((c == '[' || c == '{') && token_start) {
      if (++depth > kMaxYamlFlowDepth) {
        throw Error(Location{file, line, column},
                    "YAML nesting deeper than " + std::to_string(kMaxYamlFlowDepth) +
                        " levels of [ ] or { } (no scenario nests more than 4)");
      }
      opened = true;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    } else if (token_start && std::string_view(" \t,:]}").find(c) == std::string_view::npos) {
      if (c == '"' || c == '\'') quote = c;
      if (++scalars > kMaxYamlScalars) {
        throw Error(Location{file, line, column},
                    "more than " + std::to_string(kMaxYamlScalars) +
                        " YAML scalars (keys, values and list items; the largest allowed "
                        "scenario has about 16,000)");
      }
    }
  }
}

}  // namespace tofir::core
