// The one number grammar of options and file fields.
#include <gtest/gtest.h>

#include <optional>

#include "hybridnav/world/numbers.hpp"

using hybridnav::world::parseDecimal;

TEST(Numbers, DecimalsWithOptionalFractionAndExponent) {
  EXPECT_EQ(parseDecimal("1"), 1.0);
  EXPECT_EQ(parseDecimal("-2.5"), -2.5);
  EXPECT_EQ(parseDecimal("+0.25"), 0.25);
  EXPECT_EQ(parseDecimal(".5"), 0.5);
  EXPECT_EQ(parseDecimal("5."), 5.0);
  EXPECT_EQ(parseDecimal("1e3"), 1000.0);
  EXPECT_EQ(parseDecimal("2.5E-2"), 0.025);
  EXPECT_EQ(parseDecimal("1e+2"), 100.0);
}

TEST(Numbers, EverythingElseIsRefused) {
  for (const char* bad : {"", " 1", "1 ", "0x10", "0X1p3", "inf", "-inf", "nan", "1e", "1e+", ".",
                          "+", "-", "1.2.3", "1,5", "--1", "1e400", "1_000", "٣"})
    EXPECT_EQ(parseDecimal(bad), std::nullopt) << "'" << bad << "'";
}
