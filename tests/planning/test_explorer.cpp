#include <gtest/gtest.h>

#include <filesystem>

#include "hybridnav/core/error.hpp"
#include "hybridnav/mapping/occupancy_map.hpp"
#include "hybridnav/planning/explorer.hpp"
#include "hybridnav/planning/grid_planner.hpp"
#include "hybridnav/planning/local_controller.hpp"
#include "hybridnav/world/scene_io.hpp"
#include "test_support.hpp"

using namespace hybridnav;
using world::CellState;

namespace {

/// Two 3 m x 4 m rooms joined by a 0.8 m door in the wall at x = 3 m; the robot starts in
/// the left one, from where the right one cannot be seen.
world::Scene twoRooms() {
  auto grid = test::walledGrid(120, 80, 0.05);
  test::wallAcross(*grid, 60);
  for (int j = 36; j < 52; ++j) grid->set(60, j, CellState::Free);  // y in [1.8, 2.6)
  world::Scene s;
  s.name = "two_rooms";
  s.grid = grid;
  s.start = {1.0, 1.0, 0.0};
  s.goal = {5.0, 3.0, 0.0};
  s.time_limit = 300.0;
  s.validate();
  return s;
}

world::SimulatorConfig scoring() {
  world::SimulatorConfig c;
  c.collision_mode = world::CollisionMode::StopAndCount;
  return c;
}

}  // namespace

TEST(ExploredFraction, CountsKnownFreeCellsOfTheStartsComponent) {
  auto truth = test::walledGrid(10, 10, 1.0);  // 8 x 8 free interior
  world::OccupancyGrid belief = *truth;
  for (int j = 1; j < 9; ++j)
    for (int i = 5; i < 9; ++i) belief.set(i, j, CellState::Unknown);
  EXPECT_DOUBLE_EQ(planning::exploredFraction(belief, *truth, {1.5, 1.5}), 32.0 / 64.0);
  // A wall at column 7 cuts off columns 8: those cells are not the robot's to explore.
  test::wallAcross(*truth, 7);
  EXPECT_DOUBLE_EQ(planning::exploredFraction(belief, *truth, {1.5, 1.5}), 32.0 / 48.0);
  // Starting inside an obstacle or off the grid explores nothing.
  EXPECT_EQ(planning::exploredFraction(belief, *truth, {0.5, 0.5}), 0.0);
  const world::OccupancyGrid other(5, 5, 1.0);
  EXPECT_THROW(planning::exploredFraction(other, *truth, {1.5, 1.5}), core::InputError);
}

TEST(NavigationSession, DrivesLegAfterLegIntoOneTrajectory) {
  const world::Scene scene = world::loadScene(test::sourcePath("data/scenes/office_01.yaml"));
  world::Simulator sim(scene, scoring());
  planning::GridPlanner planner(scene.grid, {.algorithm = planning::GridAlgorithm::ThetaStar});
  planning::PurePursuit pursuit;
  planning::PlanRequest request;
  request.robot_radius = scene.robot.footprint.radius;
  request.clearance_margin = 0.15;
  const auto plan = planner.plan(scene.start, scene.goal, request);
  ASSERT_TRUE(plan.solved());
  const world::Pose2D middle = plan.path[plan.path.size() / 2];

  planning::NavigationSession session(planner, pursuit, {}, sim, 3);
  EXPECT_EQ(session.driveTo(session.state().pose), planning::LegOutcome::Reached);
  EXPECT_EQ(session.result().trajectory.size(), 1u);  // no step was needed
  EXPECT_EQ(session.driveTo(scene.goal, 1.0), planning::LegOutcome::LegTimedOut);
  EXPECT_NEAR(session.state().time, 1.0, 1e-9);
  EXPECT_EQ(session.driveTo(middle), planning::LegOutcome::Reached);
  EXPECT_LE(world::distance(session.state().pose.position(), middle.position()),
            scene.goal_tolerance);
  const double t_middle = session.state().time;
  // Back to where it started: the second leg plans afresh from where the first one ended.
  EXPECT_EQ(session.driveTo(scene.start), planning::LegOutcome::Reached);
  EXPECT_THROW(session.driveTo(scene.goal, 0.0), core::InputError);
  const planning::NavigationResult r = session.finish();
  EXPECT_TRUE(r.reached_goal);
  EXPECT_LE(world::distance(r.trajectory.back().pose.position(), scene.start.position()),
            scene.goal_tolerance);
  EXPECT_GT(r.trajectory.back().t, t_middle);
  for (std::size_t k = 1; k < r.trajectory.size(); ++k)
    ASSERT_GT(r.trajectory[k].t, r.trajectory[k - 1].t);
}

TEST(NavigationSession, StopConditionEndsTheLeg) {
  const world::Scene scene = world::loadScene(test::sourcePath("data/scenes/office_01.yaml"));
  world::Simulator sim(scene, scoring());
  planning::GridPlanner planner(scene.grid, {.algorithm = planning::GridAlgorithm::ThetaStar});
  planning::PurePursuit pursuit;
  planning::NavigationSession session(planner, pursuit, {}, sim, 3);
  const world::Vec2 start = session.state().pose.position();
  const auto moved = [&] { return world::distance(session.state().pose.position(), start) > 1.0; };
  EXPECT_EQ(session.driveTo(scene.goal, 1e300, moved), planning::LegOutcome::Stopped);
  EXPECT_GT(world::distance(session.state().pose.position(), start), 1.0);
  EXPECT_LT(world::distance(session.state().pose.position(), start), 1.1);
}

TEST(Explorer, MapsBothRoomsThroughTheDoorAndSavesTheMap) {
  const world::Scene scene = twoRooms();
  world::Simulator sim(scene, scoring());
  planning::GridPlanner planner(
      scene.grid, {.algorithm = planning::GridAlgorithm::ThetaStar, .unknown_is_free = true});
  planning::PurePursuit pursuit;
  const planning::ExplorationResult r = planning::explore(planner, pursuit, sim, {}, 1);
  EXPECT_TRUE(r.complete);
  EXPECT_GE(r.explored_fraction, 0.97);
  ASSERT_TRUE(r.map.has_value());
  ASSERT_GE(r.legs.size(), 1u);
  // The right room is out of sight from the left one: the robot must have looked through
  // the door, i.e. come within a few metres of it.
  double closest = 1e9;
  for (const auto& p : r.navigation.trajectory)
    closest = std::min(closest, world::distance(p.pose.position(), {3.0, 2.2}));
  EXPECT_LT(closest, 2.0);
  EXPECT_EQ(r.navigation.collisions, 0);
  // Every goal had room for the robot in the belief of its time and lies in true free space.
  for (const auto& leg : r.legs) {
    EXPECT_EQ(scene.grid->at(*scene.grid->cellAt(leg.goal)), CellState::Free);
    EXPECT_LE(world::distance(leg.goal, leg.target), 1.0 + 1e-9);
  }
  // Before exploring, only the left room could be known: at most half the free space.
  world::OccupancyGrid first_scan_only = *scene.grid;
  for (int j = 0; j < first_scan_only.height(); ++j)
    for (int i = 61; i < first_scan_only.width(); ++i)
      first_scan_only.set(i, j, CellState::Unknown);
  EXPECT_LT(planning::exploredFraction(first_scan_only, *scene.grid, scene.start.position()), 0.51);

  const auto path = std::filesystem::temp_directory_path() / "hybridnav_explore_test.bt";
  r.map->save(path);
  const mapping::OccupancyMap loaded = mapping::OccupancyMap::load(path);
  EXPECT_EQ(loaded.leafCount(), r.map->leafCount());
  std::filesystem::remove(path);
}

TEST(Explorer, RejectsBadSettings) {
  const world::Scene scene = twoRooms();
  world::Simulator sim(scene, scoring());
  planning::GridPlanner planner(scene.grid, {.unknown_is_free = true});
  planning::PurePursuit pursuit;
  planning::ExplorationConfig c;
  c.approach_radius = 0.0;
  EXPECT_THROW(planning::explore(planner, pursuit, sim, c, 1), core::InputError);
  c = {};
  c.max_goals = 0;
  EXPECT_THROW(planning::explore(planner, pursuit, sim, c, 1), core::InputError);
}
