#include "detector/base64_block_check.h"

#include <cstdint>
#include <string_view>

#include "core/error.h"
#include "core/message_text.h"

namespace tofir::detector {
namespace {

bool IsBase64(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '+' ||
         c == '/' || c == '=';
}

// Follows the text one character at a time: each line's indentation, whether it holds the
// "!!binary" tag (recognised across read chunks) followed by " |", and inside a block that every
// character is base64 and that the block is whole groups of four, not empty: the form tofir's
// writer (OpenCV's FileStorage with BASE64) gives every block.
class BlockScanner {
 public:
  explicit BlockScanner(const std::string& path) : path_(path) {}

  void Feed(char c) {
    if (c == '\n') {
      EndLine();
      return;
    }
    ++column_;
    if (c == '\r') return;
    if (!seen_first_) {
      if (c == ' ' || c == '\t') return;
      seen_first_ = true;
      indent_ = column_ - 1;
      if (block_indent_ >= 0 && indent_ <= block_indent_) EndBlock();
    }
    if (block_indent_ >= 0) {
      if (!IsBase64(c)) Fail("a base64 (!!binary) line holds " + core::Quoted(std::string(1, c)));
      ++block_chars_;
    }
    if (tag_on_line_) {  // what follows the tag: " |" and nothing else, as tofir writes it
      if (c == '|' && !bar_after_tag_) {
        bar_after_tag_ = true;
      } else if (c != ' ') {
        Fail("a !!binary tag must be followed by ' |' and the end of its line");
      }
      return;
    }
    // kTag is "!!" then letters: after a mismatch, a '!' still continues a "!!" prefix.
    if (kTag[matched_] == c) {
      ++matched_;
    } else {
      matched_ = c == '!' ? (matched_ == 2 ? 2 : 1) : 0;
    }
    if (matched_ == kTag.size()) {
      tag_on_line_ = true;
      matched_ = 0;
    }
  }

  void Finish() {
    if (block_indent_ >= 0) EndBlock();
  }

 private:
  static constexpr std::string_view kTag = "!!binary";

  void EndLine() {
    if (tag_on_line_ && !bar_after_tag_) {
      Fail("a !!binary tag must be followed by ' |' and the end of its line");
    }
    if (tag_on_line_) {
      block_indent_ = indent_;
      block_chars_ = 0;
    }
    ++line_;
    column_ = 0;
    seen_first_ = tag_on_line_ = bar_after_tag_ = false;
    matched_ = 0;
  }

  void EndBlock() {
    if (block_chars_ == 0) Fail("a base64 (!!binary) block is empty");
    if (block_chars_ % 4 != 0) {
      Fail("a base64 (!!binary) block ends inside a group of four characters (truncated)");
    }
    block_indent_ = -1;
  }

  [[noreturn]] void Fail(const std::string& what) const {
    throw core::Error(core::Location{path_, line_, column_}, "damaged model file: " + what);
  }

  std::string path_;
  int line_ = 1, column_ = 0, indent_ = 0;
  int block_indent_ = -1;     // indentation of the line that opened the current block; -1: none
  uint64_t block_chars_ = 0;  // base64 characters of the current block
  bool seen_first_ = false, tag_on_line_ = false, bar_after_tag_ = false;
  std::size_t matched_ = 0;  // characters of kTag matched so far
};

}  // namespace

void CheckBase64Blocks(const std::string& path, const std::string& text) {
  BlockScanner scanner(path);
  for (char c : text) scanner.Feed(c);
  scanner.Finish();
}

}  // namespace tofir::detector
