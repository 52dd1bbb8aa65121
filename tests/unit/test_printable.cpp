// printable(): file content quoted in a message never carries control bytes or bad UTF-8.
#include <gtest/gtest.h>

#include <string>

#include "pdrnav/common/printable.hpp"

namespace pdrnav {
namespace {

TEST(Printable, PlainTextAndValidUtf8PassThrough) {
  EXPECT_EQ(printable("gyro_x 1.5e-3"), "gyro_x 1.5e-3");
  EXPECT_EQ(printable("\xC2\xB0/s \xE2\x86\x92 \xF0\x9F\x9A\xB6"), "\xC2\xB0/s \xE2\x86\x92 \xF0\x9F\x9A\xB6");
}

TEST(Printable, ControlBytesDelBackslashAndBadUtf8AreEscaped) {
  EXPECT_EQ(printable(std::string("a\0b", 3)), "a\\x00b");
  EXPECT_EQ(printable("\x1b[2J\r\n\t\x7f"), "\\x1b[2J\\x0d\\x0a\\x09\\x7f");
  EXPECT_EQ(printable("C:\\x"), "C:\\x5cx");  // a literal backslash cannot pass for an escape
  EXPECT_EQ(printable("\xff\xfe"), "\\xff\\xfe");
  EXPECT_EQ(printable("\xC0\xAF"), "\\xc0\\xaf");      // overlong '/'
  EXPECT_EQ(printable("\xED\xA0\x80"), "\\xed\\xa0\\x80");  // a UTF-16 surrogate
  EXPECT_EQ(printable("\xE2\x86"), "\\xe2\\x86");      // sequence cut short
  EXPECT_EQ(printable("\x9b"), "\\x9b");              // C1 CSI on its own
}

TEST(Printable, LongTextIsCut) {
  const std::string long_text(1000, 'a');
  EXPECT_EQ(printable(long_text), std::string(40, 'a') + "...");
  EXPECT_EQ(printable(long_text, 5), "aaaaa...");
  EXPECT_EQ(printable("abc", 3), "abc");
  // A multi-byte character cut by the limit is escaped, never split into invalid UTF-8.
  EXPECT_EQ(printable("ab\xE2\x86\x92", 3), "ab\\xe2...");
}

}  // namespace
}  // namespace pdrnav
