// inflate, clearance and connected: the primitives behind the generators' guarantees.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "hybridnav/core/error.hpp"
#include "hybridnav/core/random.hpp"
#include "hybridnav/world/generators.hpp"
#include "world/independent_checks.hpp"

using namespace hybridnav::world;
using namespace hybridnav::test;
namespace core = hybridnav::core;

// ---- Connectivity primitives ----

namespace {

// A 4 m x 2 m room split by a wall at x = 2 with one gap of `gap` cells centred at y = 1.
OccupancyGrid wallWithGap(int gap) {
  OccupancyGrid g(80, 40, 0.05);
  for (int j = 0; j < 40; ++j) {
    const bool in_gap = j >= 20 - gap / 2 && j < 20 - gap / 2 + gap;
    if (!in_gap) g.set(40, j, CellState::Occupied);
  }
  return g;
}

}  // namespace

TEST(Connectivity, GapWidthDecidesWhetherADiscPasses) {
  // A disc of radius 0.2 needs a 0.4 m gap; the centre lattice lets 9 cells (0.45 m) through,
  // not 8 (0.40 m: the free centres are 0.025 m off the gap's middle).
  EXPECT_TRUE(connected(wallWithGap(9), {1.0, 1.0}, {3.0, 1.0}, 0.2));
  EXPECT_FALSE(connected(wallWithGap(8), {1.0, 1.0}, {3.0, 1.0}, 0.2));
  EXPECT_TRUE(connected(wallWithGap(8), {1.0, 1.0}, {3.0, 1.0}, 0.17));
  EXPECT_FALSE(connected(wallWithGap(0), {1.0, 1.0}, {3.0, 1.0}, 0.01));
  EXPECT_TRUE(connected(wallWithGap(0), {1.0, 1.0}, {1.5, 0.5}, 0.2));
  EXPECT_FALSE(connected(wallWithGap(9), {1.0, 1.0}, {5.0, 1.0}, 0.2));  // outside the grid
  EXPECT_FALSE(connected(wallWithGap(9), {1.0, 0.1}, {3.0, 1.0}, 0.2));  // too near the edge
}

TEST(Connectivity, UnknownCellsBlockUnlessTreatedAsFree) {
  OccupancyGrid g(40, 20, 0.1);
  for (int j = 0; j < 20; ++j) g.set(20, j, CellState::Unknown);
  EXPECT_FALSE(connected(g, {0.5, 1.0}, {3.5, 1.0}, 0.2));
  EXPECT_TRUE(connected(g, {0.5, 1.0}, {3.5, 1.0}, 0.2, true));
}

TEST(Connectivity, InflateMatchesBruteForceOnRandomGrids) {
  for (int seed = 0; seed < 5; ++seed) {
    core::Rng rng(seed);
    OccupancyGrid g(60, 45, 0.05, {-1.0, 2.0});
    for (int j = 0; j < 45; ++j)
      for (int i = 0; i < 60; ++i)
        if (rng.bernoulli(0.04)) g.set(i, j, CellState::Occupied);
    for (double r : {0.0, 0.05, 0.12, 0.2, 0.33}) {
      const OccupancyGrid inflated = inflate(g, r);
      const std::vector<char> ok = bruteTraversable(g, r);
      for (int j = 0; j < 45; ++j)
        for (int i = 0; i < 60; ++i)
          ASSERT_EQ(inflated.isFree(i, j), static_cast<bool>(ok[g.index(i, j)]))
              << "cell " << i << ", " << j << ", radius " << r << ", seed " << seed;
    }
  }
}

TEST(Connectivity, InflateMatchesTheStampedKernelOnRandomGridsAndRadii) {
  core::Rng rng(21);
  for (int trial = 0; trial < 60; ++trial) {
    const int w = rng.uniformInt(1, 70), h = rng.uniformInt(1, 50);
    const double res = rng.uniform(0.02, 1.0);
    OccupancyGrid g(w, h, res, {rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0)});
    const double p_occupied = rng.uniform(0.0, 0.15), p_unknown = rng.uniform(0.0, 0.1);
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        const double u = rng.uniform(0.0, 1.0);
        if (u < p_occupied)
          g.set(i, j, CellState::Occupied);
        else if (u < p_occupied + p_unknown)
          g.set(i, j, CellState::Unknown);
      }
    for (const double cells :
         {rng.uniform(0.0, 2.0), rng.uniform(0.0, 8.0), rng.uniform(0.0, 30.0), 0.5, 3.0}) {
      const double r = cells * res;
      for (const bool unknown_is_free : {false, true})
        ASSERT_EQ(inflate(g, r, unknown_is_free), kernelInflate(g, r, unknown_is_free))
            << w << " x " << h << " grid at " << res << " m, trial " << trial << ", radius " << r
            << (unknown_is_free ? ", unknown free" : "");
    }
  }
}

TEST(Connectivity, InflateCostDoesNotGrowWithTheRadius) {
  // A radius of 5e5 cells used to stamp a kernel of 1e12 offsets per boundary cell.
  OccupancyGrid g(50, 40, 0.05);
  g.set(10, 10, CellState::Occupied);
  const OccupancyGrid all = inflate(g, 25'000.0);
  EXPECT_EQ(all.counts().occupied, all.cells().size());
}

TEST(Connectivity, InflatingByMoreThanTheGridBlocksEveryCell) {
  // Found by fuzzing a scene: a robot radius of 4.4e79 m overflowed the int kernel reach
  // (UBSan: float to int conversion out of range).
  OccupancyGrid g(12, 7, 0.5);
  g.set(3, 3, CellState::Occupied);
  for (double r : {3.6, 6.5, 1e6, 4.4e79, 1e300}) {  // 3.6 m: every cell within reach of an edge
    const OccupancyGrid inflated = inflate(g, r);
    const std::vector<char> ok = bruteTraversable(g, std::min(r, 100.0));
    for (int j = 0; j < 7; ++j)
      for (int i = 0; i < 12; ++i) {
        ASSERT_FALSE(inflated.isFree(i, j)) << "radius " << r;
        ASSERT_FALSE(ok[g.index(i, j)]) << "radius " << r;
      }
    EXPECT_FALSE(connected(g, {0.25, 0.25}, {5.75, 3.25}, r));
  }
}

TEST(Connectivity, ClearanceIsTheDistanceToTheNearestCellSquare) {
  OccupancyGrid g(100, 100, 0.1);
  g.set(50, 50, CellState::Occupied);  // square [5.0, 5.1] x [5.0, 5.1]
  EXPECT_NEAR(clearance(g, {4.0, 5.05}, 10.0), 1.0, 1e-12);
  EXPECT_NEAR(clearance(g, {4.7, 4.6}, 10.0), 0.5, 1e-12);  // to the corner (5.0, 5.0)
  EXPECT_NEAR(clearance(g, {5.05, 5.05}, 10.0), 0.0, 1e-12);
  EXPECT_NEAR(clearance(g, {1.0, 5.0}, 10.0), 1.0, 1e-12);  // the left edge is nearer
  EXPECT_NEAR(clearance(g, {2.5, 5.05}, 0.3), 0.3, 1e-12);  // capped
  EXPECT_EQ(clearance(g, {-1.0, 5.0}, 1.0), 0.0);
}
