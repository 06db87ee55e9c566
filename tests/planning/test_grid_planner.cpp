#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "hybridnav/core/error.hpp"
#include "hybridnav/core/random.hpp"
#include "hybridnav/planning/grid_planner.hpp"
#include "hybridnav/planning/limits.hpp"
#include "hybridnav/world/map_io.hpp"
#include "test_support.hpp"

using namespace hybridnav;
using planning::GridAlgorithm;
using planning::GridPlanner;
using planning::PlanStatus;
using world::CellIndex;
using world::CellState;
using world::OccupancyGrid;

namespace {

std::shared_ptr<OccupancyGrid> emptyGrid(int w, int h) {
  return std::make_shared<OccupancyGrid>(w, h, 1.0);
}

}  // namespace

TEST(GridPlanner, OctileLengthInOpenSpace) {
  GridPlanner astar(emptyGrid(20, 20));
  const auto p = astar.searchCells({1, 1}, {11, 5});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->length_cells, 6.0 + 4.0 * std::sqrt(2.0), 1e-12);
  EXPECT_EQ(p->cells.front(), (CellIndex{1, 1}));
  EXPECT_EQ(p->cells.back(), (CellIndex{11, 5}));
}

TEST(GridPlanner, NoCornerCutting) {
  // Two blocked cells touch at a corner: the diagonal between them is not allowed.
  auto g = emptyGrid(3, 3);
  g->set(1, 0, CellState::Occupied);
  g->set(0, 1, CellState::Occupied);
  GridPlanner astar(g);
  EXPECT_FALSE(astar.searchCells({0, 0}, {1, 1}));
  // One blocked orthogonal neighbour is enough to forbid the diagonal: detour of length 2.
  auto g2 = emptyGrid(3, 3);
  g2->set(1, 0, CellState::Occupied);
  GridPlanner astar2(g2);
  const auto p = astar2.searchCells({0, 0}, {1, 1});
  ASSERT_TRUE(p);
  EXPECT_DOUBLE_EQ(p->length_cells, 2.0);
}

TEST(GridPlanner, ThetaStarIsStraightInOpenSpaceAndNeverLonger) {
  GridPlanner theta(emptyGrid(30, 30), {.algorithm = GridAlgorithm::ThetaStar});
  const auto p = theta.searchCells({2, 3}, {25, 11});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->length_cells, std::hypot(23.0, 8.0), 1e-9);
  // Random obstacles: Theta* <= A* on every solvable pair.
  core::Rng rng(7);
  auto g = emptyGrid(40, 40);
  for (int k = 0; k < 300; ++k)
    g->set(rng.uniformInt(0, 39), rng.uniformInt(0, 39), CellState::Occupied);
  GridPlanner a(g), t(g, {.algorithm = GridAlgorithm::ThetaStar});
  int solved = 0;
  for (int k = 0; k < 50; ++k) {
    const CellIndex s{rng.uniformInt(0, 39), rng.uniformInt(0, 39)};
    const CellIndex e{rng.uniformInt(0, 39), rng.uniformInt(0, 39)};
    const auto pa = a.searchCells(s, e), pt = t.searchCells(s, e);
    ASSERT_EQ(pa.has_value(), pt.has_value());
    if (!pa) continue;
    ++solved;
    EXPECT_LE(pt->length_cells, pa->length_cells + 1e-9);
    EXPECT_GE(pt->length_cells, std::hypot(e.i - s.i, e.j - s.j) - 1e-9);
  }
  EXPECT_GT(solved, 15);
}

TEST(GridPlanner, StatusValuesForExpectedFailures) {
  auto g = emptyGrid(10, 10);
  for (int j = 0; j < 10; ++j) g->set(5, j, CellState::Occupied);  // a full wall
  g->set(1, 1, CellState::Occupied);
  GridPlanner astar(g);
  const planning::PlanRequest req;
  EXPECT_EQ(astar.plan({1.5, 1.5, 0}, {8.5, 8.5, 0}, req).status, PlanStatus::StartOccupied);
  EXPECT_EQ(astar.plan({2.5, 2.5, 0}, {5.5, 8.5, 0}, req).status, PlanStatus::GoalOccupied);
  EXPECT_EQ(astar.plan({2.5, 2.5, 0}, {18.5, 8.5, 0}, req).status, PlanStatus::OutOfBounds);
  EXPECT_EQ(astar.plan({2.5, 2.5, 0}, {8.5, 8.5, 0}, req).status, PlanStatus::NoPath);
  const auto ok = astar.plan({2.5, 2.5, 0}, {3.5, 8.5, 0}, req);
  EXPECT_EQ(ok.status, PlanStatus::Exact);
  EXPECT_NEAR(ok.cost, 5.0 + std::sqrt(2.0), 1e-9);  // octile: 5 straight, 1 diagonal
}

TEST(GridPlanner, CancelAndTimeoutStopALongSearch) {
  // A maze-like comb forces many expansions before the goal is found.
  auto g = emptyGrid(400, 400);
  for (int i = 4; i < 400; i += 4)
    for (int j = 0; j < 399; ++j) g->set(i, (i / 4) % 2 ? j : 399 - j, CellState::Occupied);
  GridPlanner astar(g);
  const world::Pose2D s{1.5, 1.5, 0}, e{398.5, 398.5, 0};
  EXPECT_EQ(astar.plan(s, e, {.cancel = [] { return true; }}).status, PlanStatus::Cancelled);
  planning::PlanRequest request;
  request.time_limit = 1e-9;  // the cap: a grid search is otherwise bounded by the grid
  EXPECT_EQ(astar.plan(s, e, request).status, PlanStatus::TimeCap);
  request.time_limit = 30.0;
  EXPECT_EQ(astar.plan(s, e, request).status, PlanStatus::Exact);
}

TEST(GridPlanner, InflationClosesANarrowGap) {
  // A wall at x = 5 with a one-cell gap: passable for a point, not for a 0.6-cell radius.
  auto g = emptyGrid(11, 11);
  for (int j = 0; j < 11; ++j)
    if (j != 5) g->set(5, j, CellState::Occupied);
  GridPlanner astar(g);
  EXPECT_TRUE(astar.searchCells({1, 5}, {9, 5}, 0.0));
  EXPECT_TRUE(astar.searchCells({1, 5}, {9, 5}, 0.45));  // centre 0.5 from each wall face
  EXPECT_FALSE(astar.searchCells({1, 5}, {9, 5}, 0.55));
}

TEST(GridPlanner, RequestsBeyondTheLimitsAreInputErrors) {
  GridPlanner astar(emptyGrid(20, 20));
  const auto status = [&](double radius, double margin, double time_limit) {
    planning::PlanRequest r;
    r.robot_radius = radius;
    r.clearance_margin = margin;
    r.time_limit = time_limit;
    return astar.plan({2.5, 2.5, 0.0}, {17.5, 17.5, 0.0}, r).status;
  };
  // 1e300 m once overflowed the inflation's cell count: no inflation, an "exact" path.
  EXPECT_THROW(status(1e300, 0.0, 1.0), core::InputError);
  EXPECT_THROW(status(1e6, 0.0, 1.0), core::InputError);
  EXPECT_THROW(status(0.5, 50.0, 1.0), core::InputError);
  // 9.3e9 s overflowed the steady-clock deadline: a timeout at once.
  EXPECT_THROW(status(0.5, 0.0, 9.3e9), core::InputError);
  EXPECT_EQ(status(0.5, 0.0, planning::kMaxPlanTimeLimit), PlanStatus::Exact);
  // The largest radius plans in time on a large grid and blocks what it must: a 10 m disc
  // fits nowhere in a 20 m room whose border is a wall, but fits in a 30 m one.
  auto walled = [](int side) {
    auto g = std::make_shared<OccupancyGrid>(side, side, 0.05);
    for (int k = 0; k < side; ++k)
      for (CellIndex c :
           {CellIndex{k, 0}, CellIndex{k, side - 1}, CellIndex{0, k}, CellIndex{side - 1, k}})
        g->set(c, CellState::Occupied);
    return g;
  };
  planning::PlanRequest big;
  big.robot_radius = planning::kMaxPlanRadius;
  GridPlanner small_room(walled(400)), large_room(walled(600));
  EXPECT_EQ(small_room.plan({10.0, 10.0, 0.0}, {10.2, 10.0, 0.0}, big).status,
            PlanStatus::StartOccupied);
  EXPECT_EQ(large_room.plan({14.9, 15.0, 0.0}, {15.1, 15.0, 0.0}, big).status, PlanStatus::Exact);
}

// Known answer from published data: A* reproduces MovingAI's optimal lengths.
class MovingAiOptimal : public ::testing::TestWithParam<const char*> {};

TEST_P(MovingAiOptimal, AStarMatchesScenarioLengths) {
  const auto map = test::sharedData(std::string("movingai/") + GetParam());
  const auto scen = std::filesystem::path(map.string() + ".scen");
  if (!std::filesystem::exists(map) || !std::filesystem::exists(scen))
    GTEST_SKIP() << "no MovingAI data at " << map;
  auto grid = std::make_shared<OccupancyGrid>(world::loadMovingAiMap(map));
  GridPlanner astar(grid);
  const auto scenarios = world::loadMovingAiScen(scen);
  ASSERT_FALSE(scenarios.empty());
  // A sample spread over all buckets keeps the test fast; the benchmark runs them all.
  const std::size_t stride = std::max<std::size_t>(1, scenarios.size() / 60);
  int checked = 0;
  for (std::size_t k = 0; k < scenarios.size(); k += stride) {
    const auto& s = scenarios[k];
    const CellIndex a{s.start_x, grid->height() - 1 - s.start_y};
    const CellIndex b{s.goal_x, grid->height() - 1 - s.goal_y};
    const auto p = astar.searchCells(a, b);
    ASSERT_TRUE(p) << "scenario " << k;
    EXPECT_NEAR(p->length_cells, s.optimal_length, 1e-4) << "scenario " << k;
    ++checked;
  }
  EXPECT_GE(checked, 50);
}

INSTANTIATE_TEST_SUITE_P(FourMaps, MovingAiOptimal,
                         ::testing::Values("maze/maze512-1-0.map", "room/8room_000.map",
                                           "random/random512-10-0.map", "arena/arena.map"));
