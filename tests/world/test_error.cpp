// escaped() and quote(): the one-line rule of every echoed value.
#include <gtest/gtest.h>

#include <string>

#include "hybridnav/world/error.hpp"

using hybridnav::world::escaped;
using hybridnav::world::quote;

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
