// escaped() and quote(): the one-line rule of every echoed value.
#include <gtest/gtest.h>

#include <string>

#include "hybridnav/core/error.hpp"

using hybridnav::core::escaped;
using hybridnav::core::quote;

TEST(Escaped, WritesControlBytesOutAndKeepsEverythingElse) {
  EXPECT_EQ(escaped("plain text, 1.5 m"), "plain text, 1.5 m");
  EXPECT_EQ(escaped("a\nb\rc\td"), "a\\nb\\rc\\td");
  EXPECT_EQ(escaped(std::string("nul\0x", 5)), "nul\\x00x");
  EXPECT_EQ(escaped("bell\x07 esc\x1b del\x7f"), "bell\\x07 esc\\x1b del\\x7f");
  EXPECT_EQ(escaped("caf\xc3\xa9 C:\\maps"), "caf\xc3\xa9 C:\\maps");  // UTF-8, backslash kept
}

TEST(Escaped, EscapingTwiceChangesNothing) {
  const std::string once = escaped("P\n\x01\x7f");
  EXPECT_EQ(escaped(once), once);
}

TEST(Quote, EscapesBetweenSingleQuotes) {
  EXPECT_EQ(quote("bogus\nmodel"), "'bogus\\nmodel'");
  EXPECT_EQ(quote(""), "''");
}

TEST(Escaped, BytesThatAreNotUtf8AreWrittenOut) {
  EXPECT_EQ(escaped("caf\xc3\xa9"), "caf\xc3\xa9");  // valid UTF-8 passes
  EXPECT_EQ(escaped("a\xff"
                    "b"),
            "a\\xffb");                                      // never a UTF-8 byte
  EXPECT_EQ(escaped("\x80"), "\\x80");                       // a stray continuation byte
  EXPECT_EQ(escaped("\xc3"), "\\xc3");                       // a sequence cut short
  EXPECT_EQ(escaped("\xc0\xaf"), "\\xc0\\xaf");              // an overlong '/'
  EXPECT_EQ(escaped("\xed\xa0\x80"), "\\xed\\xa0\\x80");     // a UTF-16 surrogate
  EXPECT_EQ(escaped(escaped("x\xfey")), escaped("x\xfey"));  // still idempotent
}

TEST(Quote, LongValuesAreCutAtTheLimit) {
  const std::string long_value(100000, 'a');
  const std::string q = quote(long_value);
  EXPECT_EQ(q, "'" + std::string(hybridnav::core::kMaxQuotedBytes, 'a') + "...'");
  // Never inside an escape: 118 letters then a newline's escape "\n" (2 bytes) fit; the
  // escape of a byte 0x01 ("\x01", 4 bytes) at 118 would not, and is cut whole.
  EXPECT_EQ(quote(std::string(118, 'b') + "\x01" + "tail"), "'" + std::string(118, 'b') + "...'");
  EXPECT_EQ(quote("short"), "'short'");
}
