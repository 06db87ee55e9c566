#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "hybridnav/compose/navigation_runs.hpp"
#include "hybridnav/world/scoring.hpp"

using namespace hybridnav;
using world::CellState;
using world::OccupancyGrid;

namespace {

/// 4 m x 4 m at 0.05 m, blocked except an L-shaped corridor 1 m wide: the leg y in [0.5, 1.5]
/// for x in [0.5, 3.5] and the leg x in [2.5, 3.5] for y in [0.5, 3.5]. The block above the
/// first leg has its corner at C = (2.5, 1.5).
world::Scene lCorridor() {
  auto g = std::make_shared<OccupancyGrid>(80, 80, 0.05, world::Vec2{}, CellState::Occupied);
  for (int j = 0; j < 80; ++j)
    for (int i = 0; i < 80; ++i) {
      const double x = (i + 0.5) * 0.05, y = (j + 0.5) * 0.05;
      const bool first = x > 0.5 && x < 3.5 && y > 0.5 && y < 1.5;
      const bool second = x > 2.5 && x < 3.5 && y > 0.5 && y < 3.5;
      if (first || second) g->set(i, j, CellState::Free);
    }
  world::Scene s;
  s.name = "l_corridor";
  s.grid = g;
  s.robot.footprint.radius = 0.2;
  s.start = {1.0, 1.0, 0.0};
  s.goal = {3.0, 3.0, world::kPi / 2};
  s.goal_tolerance = 0.1;
  s.reference_length = 5.0;  // a scene's own L, longer than the shortest path
  return s;
}

/// By hand: the disc of radius r = 0.2 from A = (1, 1) to B = (3, 3) wraps the corner C with
/// tangent, arc, tangent. |AC| = |BC| = sqrt(2.5); tangents sqrt(2.5 - r^2); the point path
/// turns by pi - acos(-0.6) at C (cos ACB = (CA . CB) / 2.5 = -0.6), and each tangent leans
/// out by asin(r / sqrt(2.5)), so the arc turns by their sum.
double handShortest() {
  const double r = 0.2, d = std::sqrt(2.5);
  const double turn = (world::kPi - std::acos(-0.6)) + 2.0 * std::asin(r / d);
  return 2.0 * std::sqrt(d * d - r * r) + r * turn;  // 3.3731 m
}

}  // namespace

TEST(SplReference, ShortestFootprintPathMatchesTheHandGeometry) {
  const world::Scene s = lCorridor();
  const auto shortest = compose::shortestPathLength(s);
  ASSERT_TRUE(shortest.has_value());
  EXPECT_NEAR(handShortest(), 3.3731, 1e-4);
  // No collision-free path is shorter than the exact one; the tightened polyline is within a
  // centimetre of it (Theta* alone: 3.427 m).
  EXPECT_GE(*shortest, handShortest() - 1e-3);
  EXPECT_NEAR(*shortest, handShortest(), 0.01);
  // Cached: the same world gives the same number.
  EXPECT_EQ(compose::shortestPathLength(s), shortest);
  // The scene's own L stays the score's reference.
  EXPECT_EQ(compose::referenceLength(s), 5.0);
}

TEST(SplReference, ScoredRunUsesTheShortestPathForSplAndLForTheScores) {
  const world::Scene s = lCorridor();
  // Along the corridor's centre line: (1, 1) -> (3, 1) -> (3, 3), 4 m at 0.5 m/s, 0.5 m clear.
  planning::NavigationResult nav;
  double t = 0.0;
  auto add = [&](double x, double y) {
    nav.trajectory.push_back({t, {x, y, 0.0}});
    t += 0.1;
  };
  for (int k = 0; k < 40; ++k) add(1.0 + 0.05 * k, 1.0);
  for (int k = 0; k <= 40; ++k) add(3.0, 1.0 + 0.05 * k);
  const compose::RunRow row = compose::scoreRun(0, s, nav, compose::referenceLength(s));
  ASSERT_TRUE(row.score.success);
  EXPECT_NEAR(row.score.distance, 4.0, 1e-9);
  ASSERT_TRUE(row.score.spl_reference_length.has_value());
  // The run ends on entering the goal's 0.1 m disc: the shortest way there is 0.1 m shorter (the
  // last tangent, 1.57 m, is longer than that).
  const double into_goal = handShortest() - 0.1;
  EXPECT_DOUBLE_EQ(*row.score.spl_reference_length, *compose::shortestPathLength(s) - 0.1);
  EXPECT_NEAR(*row.score.spl_reference_length, into_goal, 0.01);
  EXPECT_NEAR(row.score.spl, into_goal / 4.0, 0.01 / 4.0);
  EXPECT_LT(row.score.spl, 0.84);  // against L it would have been 1
  EXPECT_DOUBLE_EQ(*row.score.reference_length, 5.0);
  EXPECT_DOUBLE_EQ(row.score.length_ratio, 4.0 / 5.0);
}

TEST(SplReference, SplScoreByHand) {
  EXPECT_DOUBLE_EQ(world::splScore(true, 4.0, 3.0), 0.75);
  EXPECT_DOUBLE_EQ(world::splScore(true, 2.0, 3.0), 1.0);
  EXPECT_DOUBLE_EQ(world::splScore(false, 4.0, 3.0), 0.0);
  EXPECT_DOUBLE_EQ(world::splScore(true, 4.0, 0.0), 0.0);
}
