// A cheap scan of YAML text before yaml-cpp parses it: yaml-cpp tokenises a whole file before it
// applies its own depth limit, and holds about 500 bytes per scalar, so a 16 MiB input of
// brackets took 55 s and 2.4 GB and one of 3 million numbers 1.7 GB. The scan refuses both
// shapes first, in one line at the place they go too far.
#pragma once

#include <cstdint>
#include <string>

namespace tofir::core {

// Flow collections ("[", "{") nested deeper than this are refused; no scenario nests more than 4.
inline constexpr int kMaxYamlFlowDepth = 64;
// Scalars (keys, values, list items; each word of a plain multi-word value counts) of one file:
// the largest allowed scenario (1000 people, 64 sensors) has about 16,000.
inline constexpr int64_t kMaxYamlScalars = 1000000;

// core::Error at file:line:col where `text` nests flow collections deeper than kMaxYamlFlowDepth
// or holds its (kMaxYamlScalars + 1)-th scalar. Brackets and words in comments and quoted
// scalars do not count.
void CheckYamlShape(const std::string& text, const std::string& file);

}  // namespace tofir::core
