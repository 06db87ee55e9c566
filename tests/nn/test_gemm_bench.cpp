#include <gtest/gtest.h>

#include "hybridnav/core/error.hpp"
#include "hybridnav/nn/blas.hpp"
#include "hybridnav/nn/gemm_bench.hpp"

using namespace hybridnav::nn;

namespace {

double updateFlops(const std::vector<GemmShape>& shapes) {
  double total = 0.0;
  for (const GemmShape& s : shapes) total += s.per_update * s.flops();
  return total;
}

}  // namespace

TEST(GemmBench, UpdateShapesCountTheUpdatesFlopsByHand) {
  // Actor 2-3-1, critics 3-3-1, one sample. MACs: actor a = 2*3 + 3*1 = 9 (first layer 6),
  // critic c = 3*3 + 3*1 = 12 (first layer 9). Every update: target actor a; per critic
  // target c, forward c, weight grads c, input grads c - 9. Every 2nd: actor a, critic c,
  // critic input grads c, actor weight grads a, actor input grads a - 6.
  // 2 * (9 + 2 * 39 + (9 + 12 + 12 + 9 + 3) / 2) = 219 FLOPs.
  EXPECT_DOUBLE_EQ(updateFlops(td3UpdateShapes(2, {3}, 1, 1)), 219.0);
  EXPECT_DOUBLE_EQ(updateFlops(td3UpdateShapes(2, {3}, 1, 5)), 5 * 219.0);
}

TEST(GemmBench, UpdateShapesAreTheNetworksProducts) {
  const std::vector<GemmShape> shapes = td3UpdateShapes(24, {800, 600}, 2, 40);
  // The critic's 800 -> 600 layer: forward W^T x (600 x 40 from 800), weight gradient
  // x dy^T (800 x 600 from 40), input gradient W dy (800 x 40 from 600).
  int found = 0;
  for (const GemmShape& s : shapes) {
    if (s.role == "critic 800->600 forward") {
      EXPECT_TRUE(s.trans_a && !s.trans_b);
      EXPECT_EQ(std::tie(s.m, s.n, s.k), std::make_tuple(600, 40, 800));
      EXPECT_DOUBLE_EQ(s.per_update, 4.5);
      ++found;
    }
    if (s.role == "critic 800->600 weight grad") {
      EXPECT_TRUE(!s.trans_a && s.trans_b);
      EXPECT_EQ(std::tie(s.m, s.n, s.k), std::make_tuple(800, 600, 40));
      ++found;
    }
    if (s.role == "critic 800->600 input grad") {
      EXPECT_EQ(std::tie(s.m, s.n, s.k), std::make_tuple(800, 40, 600));
      ++found;
    }
    EXPECT_NE(s.role, "actor 24->800 input grad");  // data below the actor needs no gradient
  }
  EXPECT_EQ(found, 3);
}

TEST(GemmBench, MixRateIsWorkOverTime) {
  // Two products of 2 and 6 GFLOP per update at 10 and 30 GFLOP/s: 8 GFLOP in 0.4 s.
  const GemmShape a{"a", false, false, 1000, 1000, 1000, 1.0};
  const GemmShape b{"b", false, false, 1000, 1000, 1000, 3.0};
  EXPECT_DOUBLE_EQ(mixGflops({a, b}, {10.0, 30.0}), 20.0);
  EXPECT_THROW(mixGflops({a}, {0.0}), std::invalid_argument);
  EXPECT_THROW(mixGflops({a, b}, {1.0}), std::invalid_argument);
}

TEST(GemmBench, TimesEveryKernelAndRejectsUnknownOnes) {
  const GemmShape s{"small", true, false, 32, 16, 24, 1.0};
  const std::string before = gemmKernel();
  for (const std::string& name : gemmKernels()) EXPECT_GT(gemmShapeGflops(name, s, 0.001), 0.0);
  EXPECT_EQ(gemmKernel(), before);
  EXPECT_THROW(gemmShapeGflops("no-such-kernel", s, 0.001), hybridnav::core::InputError);
}
