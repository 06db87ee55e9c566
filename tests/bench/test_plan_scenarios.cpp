#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "hybridnav/bench/plan_benchmark.hpp"
#include "hybridnav/core/random.hpp"
#include "world/loader_fixtures.hpp"

using namespace hybridnav;
using world::CellState;
using world::OccupancyGrid;
using world::Pose2D;

namespace {

std::vector<Pose2D> path(std::initializer_list<std::pair<double, double>> pts) {
  std::vector<Pose2D> out;
  for (const auto& [x, y] : pts) out.push_back({x, y, 0.0});
  return out;
}

/// Independent reference for a point on a 1 m grid: the Euclidean distance to the nearest
/// blocked cell square among the 3 x 3 cells around it (0 inside one; outside blocks).
double distanceToBlocked(const OccupancyGrid& g, double x, double y) {
  const int i = static_cast<int>(std::floor(x)), j = static_cast<int>(std::floor(y));
  double best = 1e9;
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di) {
      if (g.at(i + di, j + dj) == CellState::Free) continue;
      const double dx = std::max({i + di - x, 0.0, x - (i + di + 1)});
      const double dy = std::max({j + dj - y, 0.0, y - (j + dj + 1)});
      best = std::min(best, std::hypot(dx, dy));
    }
  return best;
}

/// Smallest distanceToBlocked over `samples` + 1 evenly spaced points of the segment, and
/// whether some sample lies inside a blocked cell by more than 1e-6 (every side).
std::pair<double, bool> sampleSegment(const OccupancyGrid& g, Pose2D a, Pose2D b, int samples) {
  double nearest = 1e9;
  bool inside = false;
  for (int k = 0; k <= samples; ++k) {
    const double s = static_cast<double>(k) / samples;
    const double x = a.x + s * (b.x - a.x), y = a.y + s * (b.y - a.y);
    nearest = std::min(nearest, distanceToBlocked(g, x, y));
    const int i = static_cast<int>(std::floor(x)), j = static_cast<int>(std::floor(y));
    const double in = std::min({x - i, i + 1 - x, y - j, j + 1 - y});
    if (in > 1e-6 && g.at(i, j) != CellState::Free) inside = true;
  }
  return {nearest, inside};
}

}  // namespace

TEST(PathChecks, PointOnGridSeparatesCrossingFromTouching) {
  // 6 x 6 cells of 1 m; cells (2, 2) and (3, 3) blocked: they meet at the corner (3, 3).
  auto g = std::make_shared<OccupancyGrid>(6, 6, 1.0);
  g->set(2, 2, CellState::Occupied);
  g->set(3, 3, CellState::Occupied);
  const auto check = bench::pointOnGridCheck(g);
  EXPECT_TRUE(check(path({{0.5, 0.5}, {5.5, 0.5}})));
  EXPECT_FALSE(check(path({{0.5, 2.5}, {5.5, 2.5}})));  // through cell (2, 2)
  EXPECT_TRUE(check(path({{2.0, 0.5}, {2.0, 5.5}})));   // along the left edge of (2, 2)
  EXPECT_TRUE(check(path({{0.5, 3.0}, {2.7, 3.0}})));   // along the top edge of (2, 2)
  // Exactly through the shared corner, between the two blocked cells: touches only.
  EXPECT_TRUE(check(path({{2.5, 3.5}, {3.5, 2.5}})));
  EXPECT_TRUE(check(path({{0.0, 6.0}, {6.0, 0.0}})));
  // x + y = 4.01 clips the lower-left corner of (2, 2) by 0.01 / sqrt(2) m.
  EXPECT_FALSE(check(path({{0.5, 3.51}, {3.51, 0.5}})));
  EXPECT_TRUE(check(path({{0.5, 3.49}, {3.49, 0.5}})));
  EXPECT_FALSE(check(path({{2.5, 2.5}})));              // a single point inside a blocked cell
  EXPECT_FALSE(check(path({{0.5, 0.5}, {6.5, 0.5}})));  // leaves the grid
  EXPECT_FALSE(check(path({{0.5, 0.5}, {std::nan(""), 0.5}})));
  EXPECT_FALSE(check({}));
  // An unknown cell blocks too.
  g->set(0, 5, CellState::Unknown);
  EXPECT_FALSE(bench::pointOnGridCheck(g)(path({{0.5, 5.5}, {1.5, 5.5}})));
}

TEST(PathChecks, PointOnGridAgreesWithDenseSamplingOnRandomSegments) {
  core::Rng rng(42);
  auto g = std::make_shared<OccupancyGrid>(20, 20, 1.0);
  for (int k = 0; k < 60; ++k)
    g->set(rng.uniformInt(0, 19), rng.uniformInt(0, 19), CellState::Occupied);
  const auto check = bench::pointOnGridCheck(g);
  int blocked = 0, clear = 0;
  constexpr int kSamples = 10000;  // spacing below 20 * sqrt(2) / 1e4 = 2.9e-3 m
  for (int k = 0; k < 1000; ++k) {
    const Pose2D a{rng.uniform(0.0, 20.0), rng.uniform(0.0, 20.0), 0.0};
    const Pose2D b{rng.uniform(0.0, 20.0), rng.uniform(0.0, 20.0), 0.0};
    const bool ok = check({a, b});
    const auto [nearest, inside] = sampleSegment(*g, a, b, kSamples);
    // A sample inside a blocked cell is a crossing. Samples all farther than half the spacing
    // from every blocked cell leave no room for one between them (distance is 1-Lipschitz).
    if (inside) {
      EXPECT_FALSE(ok) << a.x << "," << a.y << " -> " << b.x << "," << b.y;
    }
    if (nearest > 1.5e-3) {
      EXPECT_TRUE(ok) << a.x << "," << a.y << " -> " << b.x << "," << b.y;
    }
    (ok ? clear : blocked) += 1;
  }
  EXPECT_GT(blocked, 100);
  EXPECT_GT(clear, 100);
}

TEST(PathChecks, SweptDiscAllowsTouchingAndCatchesOverlapBetweenVertices) {
  // A free 10 x 10 m grid with one disc obstacle of radius 1 at (5, 5); robot radius 0.5.
  const OccupancyGrid grid(100, 100, 0.1);
  const std::vector<world::Shape> shapes{world::Circle{{5.0, 5.0}, 1.0}};
  const auto check = bench::sweptFootprintCheck(bench::truthWorld(grid, shapes, 0.5, true));
  // Tangent: the line y = 3.5 passes exactly 1.5 m from the centre.
  EXPECT_TRUE(check(path({{1.0, 3.5}, {9.0, 3.5}})));
  EXPECT_TRUE(check(path({{1.0, 3.49}, {9.0, 3.49}})));
  // 0.01 m of overlap midway between two vertices far apart.
  EXPECT_FALSE(check(path({{1.0, 3.51}, {9.0, 3.51}})));
  EXPECT_TRUE(check(path({{5.0, 3.0}})));   // a single free point
  EXPECT_FALSE(check(path({{5.0, 3.6}})));  // a single overlapping point
  // Outside the grid blocks: a disc centred 0.4 m from the edge overlaps it.
  EXPECT_FALSE(check(path({{0.4, 1.0}, {0.4, 9.0}})));
}

TEST(PathChecks, TruthWorldUsesTheGridUnlessShapesOnly) {
  OccupancyGrid grid(50, 50, 0.1);
  for (int j = 0; j < 50; ++j) grid.set(25, j, CellState::Occupied);  // a wall at x in [2.5, 2.6)
  const auto crossing = path({{1.0, 2.5}, {4.0, 2.5}});
  EXPECT_FALSE(bench::sweptFootprintCheck(bench::truthWorld(grid, {}, 0.2, false))(crossing));
  EXPECT_TRUE(bench::sweptFootprintCheck(bench::truthWorld(grid, {}, 0.2, true))(crossing));
  test::expectInputError([&] { bench::truthWorld(grid, {}, -0.1, false); }, {"radius"});
}

TEST(PlanScenarios, BucketRanges) {
  const auto r = bench::parseBucketRange("40-");
  EXPECT_TRUE(r.contains(40));
  EXPECT_TRUE(r.contains(1000));
  EXPECT_FALSE(r.contains(39));
  const auto s = bench::parseBucketRange("3-5");
  EXPECT_FALSE(s.contains(2));
  EXPECT_TRUE(s.contains(5));
  EXPECT_FALSE(s.contains(6));
  EXPECT_TRUE(bench::parseBucketRange("-2").contains(0));
  EXPECT_FALSE(bench::parseBucketRange("-2").contains(3));
  EXPECT_TRUE(bench::parseBucketRange("7").contains(7));
  EXPECT_FALSE(bench::parseBucketRange("7").contains(8));
  for (const char* bad : {"", "-", "x", "4-2", "1-2-3", "-5-", "2.5"})
    test::expectInputError([&] { bench::parseBucketRange(bad, "--buckets"); }, {"--buckets"});
}

TEST(PlanScenarios, BarnWorldLists) {
  const auto test_split = bench::parseBarnWorlds("test");
  ASSERT_EQ(test_split.size(), 50u);
  for (int k : test_split) EXPECT_EQ(k % 6, 0);
  EXPECT_EQ(test_split.back(), 294);
  EXPECT_EQ(bench::parseBarnWorlds("all").size(), 300u);
  EXPECT_EQ(bench::parseBarnWorlds("12,3-5,4"), (std::vector<int>{3, 4, 5, 12}));
  const auto train = bench::parseBarnWorlds("train");  // the other 250, never a test world
  ASSERT_EQ(train.size(), 250u);
  for (int k : train) EXPECT_NE(k % 6, 0);
  for (const char* bad : {"", "1,,2", "a", "5-3", "-1", "1-", "300", "299-300"})
    test::expectInputError([&] { bench::parseBarnWorlds(bad, "--worlds"); }, {"--worlds"});
}

TEST(PlanScenarios, MovingAiCoordinatesBucketsAndSampling) {
  test::TempDir dir;
  // 4 wide, 3 high; row 0 of the file is the top.
  const auto map = dir.write("t.map", "type octile\nheight 3\nwidth 4\nmap\n....\n.@..\n....\n");
  std::string scen = "version 1\n";
  for (int k = 0; k < 10; ++k)
    scen += std::to_string(k / 2) + "\tt.map\t4\t3\t" + std::to_string(k % 4) + "\t0\t3\t2\t" +
            std::to_string(k) + ".5\n";
  const auto scen_file = dir.write("t.map.scen", scen);

  const auto all = bench::loadMovingAiScenarios(map, scen_file);
  ASSERT_EQ(all.scenarios.size(), 10u);
  EXPECT_EQ(all.name, "movingai_t");
  EXPECT_DOUBLE_EQ(all.robot_radius, 0.0);
  // (x, y) = (1, 0) in file terms is the top row: cell (1, 2), centre (1.5, 2.5).
  EXPECT_DOUBLE_EQ(all.scenarios[1].start.x, 1.5);
  EXPECT_DOUBLE_EQ(all.scenarios[1].start.y, 2.5);
  EXPECT_DOUBLE_EQ(all.scenarios[1].goal.x, 3.5);  // (3, 2): bottom row, cell (3, 0)
  EXPECT_DOUBLE_EQ(all.scenarios[1].goal.y, 0.5);
  EXPECT_DOUBLE_EQ(all.scenarios[1].reference_length, 1.5);
  EXPECT_EQ(all.scenarios[9].bucket, 4);
  // The blocked cell is '@' at file (1, 1): grid cell (1, 1).
  EXPECT_EQ(all.maps[0].grid->at(1, 1), CellState::Occupied);

  bench::MovingAiSelection top_buckets;
  top_buckets.buckets = bench::parseBucketRange("3-");
  const auto high = bench::loadMovingAiScenarios(map, scen_file, top_buckets);
  ASSERT_EQ(high.scenarios.size(), 4u);
  EXPECT_EQ(high.scenarios.front().id, 6);

  bench::MovingAiSelection spread;
  spread.limit = 4;
  const auto s = bench::loadMovingAiScenarios(map, scen_file, spread);
  std::vector<int> ids;
  for (const auto& sc : s.scenarios) ids.push_back(sc.id);
  EXPECT_EQ(ids, (std::vector<int>{0, 2, 5, 7}));  // floor(k * 10 / 4)

  bench::MovingAiSelection top;
  top.limit = 3;
  top.sampling = bench::Sampling::Top;
  ids.clear();
  for (const auto& sc : bench::loadMovingAiScenarios(map, scen_file, top).scenarios)
    ids.push_back(sc.id);
  EXPECT_EQ(ids, (std::vector<int>{7, 8, 9}));

  bench::MovingAiSelection none;
  none.buckets = bench::parseBucketRange("50-");
  test::expectInputError([&] { bench::loadMovingAiScenarios(map, scen_file, none); },
                         {"t.map.scen", "no scenario"});
  const auto wrong = dir.write("w.scen", "version 1\n0\tt.map\t5\t3\t0\t0\t1\t1\t1.0\n");
  test::expectInputError([&] { bench::loadMovingAiScenarios(map, wrong); },
                         {"w.scen:2", "5 x 3", "4 x 3"});
}
