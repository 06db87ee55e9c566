#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/core/random.hpp"
#include "hybridnav/mapping/distance_map.hpp"
#include "hybridnav/mapping/frontiers.hpp"
#include "hybridnav/mapping/occupancy_map.hpp"

using namespace hybridnav;
using mapping::DistanceMap;
using mapping::OccupancyMap;
using world::CellState;
using world::OccupancyGrid;

namespace {

OccupancyGrid randomGrid(int w, int h, double res, world::Vec2 origin, std::uint64_t seed) {
  OccupancyGrid g(w, h, res, origin);
  core::Rng rng(seed);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const double u = rng.uniform();
      g.set(i, j, u < 0.15 ? CellState::Occupied : u < 0.25 ? CellState::Unknown : CellState::Free);
    }
  return g;
}

std::filesystem::path tempPath(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("hybridnav_test_" + name);
}

}  // namespace

TEST(OccupancyMap, FromGridProjectsBackExactly) {
  // An origin that is not a multiple of the resolution exercises the key mapping.
  const OccupancyGrid g = randomGrid(37, 23, 0.15, {-4.5, 0.075}, 3);
  const OccupancyMap m = OccupancyMap::fromGrid(g);
  EXPECT_EQ(m.toGrid(), g);
  for (int j = 0; j < g.height(); ++j)
    for (int i = 0; i < g.width(); ++i) ASSERT_EQ(m.state(g.cellCenter(i, j)), g.at(i, j));
}

TEST(OccupancyMap, SaveLoadKeepsTheTree) {
  const OccupancyGrid g = randomGrid(40, 30, 0.05, {0.0, 0.0}, 5);
  const OccupancyMap m = OccupancyMap::fromGrid(g);
  const auto path = tempPath("map.bt");
  m.save(path);
  const OccupancyMap back = OccupancyMap::load(path);
  EXPECT_EQ(back.leafCount(), m.leafCount());
  for (int j = 0; j < g.height(); ++j)
    for (int i = 0; i < g.width(); ++i) ASSERT_EQ(back.state(g.cellCenter(i, j)), g.at(i, j));
  // A truncated file and a foreign file are clear errors.
  const std::string bytes = core::readFile(path);
  core::writeFileAtomic(path, bytes.substr(0, bytes.size() / 2));
  EXPECT_THROW(OccupancyMap::load(path), core::InputError);
  core::writeFileAtomic(path, "P5\n2 2\n255\nabcd");
  EXPECT_THROW(OccupancyMap::load(path), core::InputError);
  EXPECT_THROW(OccupancyMap::load(tempPath("missing.bt")), core::InputError);
  std::filesystem::remove(path);
}

TEST(OccupancyMap, ScanClearsAlongBeamsAndMarksHits) {
  // Four beams from (2.025, 2.025): +x hits at 1.5 m, +y reads max range (clears only),
  // -x is damaged (0: ignored), -y hits at 1.0 m.
  const OccupancyGrid extent(80, 80, 0.05);
  OccupancyMap m(extent);
  world::LidarSpec spec;
  spec.beams = 4;
  spec.max_range = 1.2;
  const std::vector<float> ranges = {0.0f, 1.0f, 1.5f, 1.2f};  // -pi, -pi/2, 0, pi/2
  // (beam 2 at 1.5 m is beyond max range 1.2: reads as max range and only clears)
  const world::Pose2D pose{2.025, 2.025, 0.0};
  const std::uint64_t v0 = m.version();
  m.insertScan(pose, spec, ranges);
  EXPECT_GT(m.version(), v0);
  EXPECT_EQ(m.state({2.025, 2.025 - 0.5}), CellState::Free);
  EXPECT_EQ(m.state({2.025, 2.025 - 1.0}), CellState::Occupied);
  EXPECT_EQ(m.state({2.025, 2.025 - 1.2}), CellState::Unknown);  // beyond the hit
  EXPECT_EQ(m.state({2.025 + 1.0, 2.025}), CellState::Free);
  EXPECT_EQ(m.state({2.025 + 1.2, 2.025}), CellState::Free);  // max range: no mark
  EXPECT_EQ(m.state({2.025, 2.025 + 1.1}), CellState::Free);
  EXPECT_EQ(m.state({2.025 - 0.5, 2.025}), CellState::Unknown);  // damaged beam
  EXPECT_EQ(m.state({3.0, 3.0}), CellState::Unknown);
  const auto c = m.counts();
  EXPECT_EQ(c.occupied, 1u);
  // The same scan again changes no cell state.
  const std::uint64_t v1 = m.version();
  m.insertScan(pose, spec, ranges);
  EXPECT_EQ(m.version(), v1);
}

TEST(DistanceMap, MatchesBruteForceCentreDistances) {
  const OccupancyGrid g = randomGrid(45, 31, 0.1, {1.0, -2.0}, 11);
  const DistanceMap d(g, {.unknown_is_occupied = false, .max_distance = 100.0});
  for (int j = 0; j < g.height(); ++j)
    for (int i = 0; i < g.width(); ++i) {
      double best = 1e9;
      for (int b = 0; b < g.height(); ++b)
        for (int a = 0; a < g.width(); ++a)
          if (g.at(a, b) == CellState::Occupied)
            best = std::min(best, std::hypot(a - i, b - j) * 0.1);
      ASSERT_NEAR(d.cellDistance(i, j), best, 1e-5) << i << "," << j;
    }
}

TEST(DistanceMap, ClearanceToAWallAlongAnAxisIsExact) {
  OccupancyGrid g(50, 20, 0.1);
  for (int j = 0; j < 20; ++j) g.set(40, j, CellState::Occupied);  // wall face at x = 4.0
  const DistanceMap d(g);
  EXPECT_NEAR(d.clearance(g.cellCenter(20, 10)), 4.0 - 2.05, 1e-6);
  EXPECT_NEAR(d.clearance({3.0, 1.05}), 1.0, 1e-6);  // between centres along x: linear
  EXPECT_DOUBLE_EQ(d.clearance({4.05, 1.0}), 0.0);   // inside the wall
  EXPECT_DOUBLE_EQ(d.clearance({-1.0, 1.0}), 0.0);   // outside the grid
}

TEST(DistanceMap, IncrementalUpdateEqualsFullRecompute) {
  OccupancyGrid g = randomGrid(120, 90, 0.05, {0, 0}, 21);
  DistanceMap inc(g, {.max_distance = 0.6});
  core::Rng rng(4);
  for (int round = 0; round < 5; ++round) {
    const int ci = rng.uniformInt(0, 119), cj = rng.uniformInt(0, 89);
    for (int j = cj; j < std::min(90, cj + 6); ++j)
      for (int i = ci; i < std::min(120, ci + 4); ++i)
        g.set(i, j, rng.bernoulli(0.5) ? CellState::Occupied : CellState::Free);
    inc.update(g);
    const DistanceMap full(g, {.max_distance = 0.6});
    for (int j = 0; j < 90; ++j)
      for (int i = 0; i < 120; ++i)
        ASSERT_FLOAT_EQ(inc.cellDistance(i, j), full.cellDistance(i, j));
  }
}

TEST(Frontiers, BoundaryBetweenKnownAndUnknown) {
  // Left 10 columns free, right 10 unknown, with a wall closing the top row: one frontier
  // of 9 cells along column 9.
  OccupancyGrid g(20, 10, 0.5, {0, 0}, CellState::Unknown);
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 10; ++i) g.set(i, j, j == 9 ? CellState::Occupied : CellState::Free);
  g.set(3, 3, CellState::Unknown);  // an isolated unknown cell: a 4-cell frontier ring
  const auto fs = mapping::findFrontiers(g, 5);
  ASSERT_EQ(fs.size(), 1u);
  EXPECT_EQ(fs[0].size(), 9u);
  EXPECT_NEAR(fs[0].centroid.x, 4.75, 1e-12);
  EXPECT_NEAR(fs[0].centroid.y, 2.25, 1e-12);
  EXPECT_EQ(mapping::findFrontiers(g, 1).size(), 2u);
}
