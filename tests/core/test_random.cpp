#include <gtest/gtest.h>

#include "hybridnav/core/random.hpp"

using hybridnav::core::Rng;

TEST(RngState, SetStateContinuesTheStreamExactlyIncludingTheCachedNormal) {
  Rng a(123);
  for (int i = 0; i < 5; ++i) a.next();
  a.normal();  // leaves the second value of the polar pair cached
  const Rng::State saved = a.state();
  ASSERT_TRUE(saved.has_spare);

  Rng b(999);  // a different stream, overwritten below
  b.setState(saved);
  for (int i = 0; i < 100; ++i) {
    ASSERT_EQ(a.normal(), b.normal()) << i;
    ASSERT_EQ(a.next(), b.next()) << i;
  }
}

TEST(RngState, StateOfAFreshGeneratorMatchesReseeding) {
  Rng a(7), b(8);
  b.setState(Rng(7).state());
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a.next(), b.next());
  EXPECT_FALSE(Rng(7).state().has_spare);
}
