#include "core/message_text.h"

#include <gtest/gtest.h>

#include <string>

#include "core/error.h"

namespace tofir::core {
namespace {

TEST(MessageText, EscapesControlCharacters) {
  EXPECT_EQ(EscapeControlCharacters("a\nb\rc\td"), "a\\nb\\rc\\td");
  EXPECT_EQ(EscapeControlCharacters(std::string("x\0y", 3)), "x\\x00y");
  EXPECT_EQ(EscapeControlCharacters("\x1b[31m\x7f"), "\\x1b[31m\\x7f");
  EXPECT_EQ(EscapeControlCharacters("gr\xc3\xbc\xc3\x9f"), "gr\xc3\xbc\xc3\x9f");  // UTF-8 kept
}

TEST(MessageText, EchoTextIsShortenedWithAnEllipsis) {
  EXPECT_EQ(EchoText("length_m"), "length_m");
  const std::string exact(kMaxEchoedChars, 'k');
  EXPECT_EQ(EchoText(exact), exact);
  EXPECT_EQ(EchoText(exact + "k"), exact + "...");
  EXPECT_EQ(EchoText(std::string(16 << 20, 'k')), exact + "...");
  // Escapes count with their full width: 40 line breaks fill the 80 characters.
  EXPECT_EQ(EchoText(std::string(41, '\n')),
            EscapeControlCharacters(std::string(40, '\n')) + "...");
  // A cut never splits a UTF-8 sequence: 79 ASCII letters, then a two-byte letter.
  EXPECT_EQ(EchoText(std::string(79, 'a') + "\xc3\xbc" + "z"), std::string(79, 'a') + "...");
  EXPECT_EQ(Quoted("a\nb"), "'a\\nb'");
}

TEST(MessageText, EveryErrorIsOneLine) {
  const Error e(Location{"dir\n/bad\t.yaml", 3, 4}, "key\nvalue");
  EXPECT_STREQ(e.what(), "dir\\n/bad\\t.yaml:3:4: key\\nvalue");
  EXPECT_EQ(e.message(), "key\\nvalue");
  EXPECT_STREQ(Error("one\ntwo\r\n").what(), "one\\ntwo\\r\\n");
}

}  // namespace
}  // namespace tofir::core
