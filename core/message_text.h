// User text inside error messages (STYLE.md "Errors"): every error stays one line, and a key,
// value or name echoed from an input is bounded, so a hostile input cannot make a huge or
// multi-line message.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace tofir::core {

// The most characters of one echoed key, value or name (longer ones end in "...").
inline constexpr std::size_t kMaxEchoedChars = 80;

// `text` with control characters escaped: \n, \r, \t, and \xNN for the other bytes below 0x20
// and 0x7f. Bytes from 0x80 (UTF-8) are kept.
std::string EscapeControlCharacters(std::string_view text);

// `text` escaped and cut to kMaxEchoedChars characters plus "..." when longer (never inside a
// UTF-8 sequence).
std::string EchoText(std::string_view text);

// EchoText between single quotes, the way messages quote a value: 'lenght_m'.
std::string Quoted(std::string_view text);

}  // namespace tofir::core
