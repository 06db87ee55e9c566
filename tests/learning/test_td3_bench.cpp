#include <gtest/gtest.h>

#include "hybridnav/learning/blas.hpp"
#include "hybridnav/learning/td3_bench.hpp"

using namespace hybridnav::learning;

TEST(Td3Bench, CountsTimedUpdatesAndNamesTheBlasCore) {
  const Td3BenchResult r = td3Bench(6, {16, 16}, 8, 0.02);
  EXPECT_GE(r.updates, 4);
  EXPECT_GE(r.seconds, 0.02);
  EXPECT_DOUBLE_EQ(r.updates_per_second, static_cast<double>(r.updates) / r.seconds);
  EXPECT_GT(r.gflops, 0.0);
  EXPECT_FALSE(r.blas_core.empty());
}

TEST(Blas, ThreadCountCanBeSet) {
  const int before = blasThreads();
  setBlasThreads(1);
  EXPECT_EQ(blasThreads(), 1);
  setBlasThreads(before);
}
