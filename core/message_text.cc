#include "core/message_text.h"

#include <cstdio>

namespace tofir::core {
namespace {

// One byte as it appears in a message.
std::string EscapedByte(char c) {
  switch (c) {
    case '\n':
      return "\\n";
    case '\r':
      return "\\r";
    case '\t':
      return "\\t";
    default:
      break;
  }
  const auto byte = static_cast<unsigned char>(c);
  if (byte >= 0x20 && byte != 0x7f) return std::string(1, c);
  char hex[5];
  std::snprintf(hex, sizeof(hex), "\\x%02x", byte);
  return hex;
}

bool IsUtf8Continuation(char c) { return (static_cast<unsigned char>(c) & 0xC0) == 0x80; }

// Drops the bytes of the UTF-8 sequence that `next` would have continued.
void DropPartialSequence(std::string* out, char next) {
  if (!IsUtf8Continuation(next)) return;
  while (!out->empty() && IsUtf8Continuation(out->back())) out->pop_back();
  if (!out->empty() && static_cast<unsigned char>(out->back()) >= 0xC0) out->pop_back();
}

}  // namespace

std::string EscapeControlCharacters(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) out += EscapedByte(c);
  return out;
}

std::string EchoText(std::string_view text) {
  std::string out;
  for (const char c : text) {
    const std::string piece = EscapedByte(c);
    if (out.size() + piece.size() > kMaxEchoedChars) {
      DropPartialSequence(&out, c);
      return out + "...";
    }
    out += piece;
  }
  return out;
}

std::string Quoted(std::string_view text) { return "'" + EchoText(text) + "'"; }

}  // namespace tofir::core
