// Obstacles the map does not hold: seeded, on the route, never on start or goal, never
// closing the way, and absent from the grid a planner reads.
#include <gtest/gtest.h>

#include <cmath>
#include <variant>

#include "hybridnav/core/error.hpp"
#include "hybridnav/world/generators.hpp"
#include "hybridnav/world/scene.hpp"
#include "hybridnav/world/scene_io.hpp"
#include "hybridnav/world/unseen_obstacles.hpp"
#include "loader_fixtures.hpp"
#include "test_support.hpp"

using namespace hybridnav;
using world::Box;
using world::Circle;
using world::Shape;
using world::Vec2;

namespace {

/// A 10 m x 4 m corridor, start on the left, goal on the right: the route is the line y = 2.
world::Scene corridor() {
  world::Scene s;
  s.grid = test::walledGrid(200, 80, 0.05);
  s.robot.footprint.radius = 0.2;
  s.start = {1.0, 2.0, 0.0};
  s.goal = {9.0, 2.0, 0.0};
  return s;
}

Vec2 centreOf(const Shape& s) {
  return std::holds_alternative<Circle>(s) ? std::get<Circle>(s).center : std::get<Box>(s).center;
}

}  // namespace

TEST(UnseenObstacles, SeededOnTheRouteAndClearOfStartAndGoal) {
  const world::Scene scene = corridor();
  world::UnseenObstaclesConfig c;
  c.count = 4;
  const auto a = world::placeUnseenObstacles(scene, c, 7);
  const auto b = world::placeUnseenObstacles(scene, c, 7);
  ASSERT_EQ(a.size(), 4u);
  EXPECT_EQ(a, b);  // the same seed, the same obstacles
  EXPECT_NE(world::placeUnseenObstacles(scene, c, 8), a);
  for (const Shape& s : a) {
    const Vec2 p = centreOf(s);
    // The 4-connected route of this corridor runs along y = 2.025 (a cell centre): centres lie
    // within max_offset of it, and at least keep_out from start and goal along it.
    EXPECT_LE(std::abs(p.y - 2.025), c.max_offset + 1e-9);
    EXPECT_GE(p.x, 1.0 + c.keep_out - c.max_offset - 1e-9);
    EXPECT_LE(p.x, 9.0 - c.keep_out + c.max_offset + 1e-9);
  }
  // The planner's map is the scene's grid: nothing was drawn into it.
  EXPECT_EQ(scene.grid->counts().occupied, test::walledGrid(200, 80, 0.05)->counts().occupied);
  // With every obstacle in the world, the robot still gets from start to goal.
  const world::OccupancyGrid truth = world::withShapes(*scene.grid, a);
  EXPECT_GT(truth.counts().occupied, scene.grid->counts().occupied);
  EXPECT_TRUE(world::connected(truth, scene.start.position(), scene.goal.position(), 0.2));
}

TEST(UnseenObstacles, NeverCloseTheOnlyWay) {
  // A corridor 0.7 m wide: a 0.6 m obstacle anywhere in it would leave less than the robot's
  // 0.4 m; each such draw is refused, so fewer (possibly none) are placed, and the way stays.
  world::Scene scene = corridor();
  auto grid = std::make_shared<world::OccupancyGrid>(*scene.grid);
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 80; ++j)
      if (j < 33 || j > 46) grid->set(i, j, world::CellState::Occupied);
  scene.grid = grid;
  world::UnseenObstaclesConfig c;
  c.count = 5;
  c.min_size = 0.6;
  c.max_size = 0.6;
  c.max_offset = 0.0;
  const auto placed = world::placeUnseenObstacles(scene, c, 3);
  EXPECT_TRUE(world::connected(world::withShapes(*scene.grid, placed), scene.start.position(),
                               scene.goal.position(), 0.2));
  EXPECT_TRUE(placed.empty()) << placed.size();
}

TEST(UnseenObstacles, ASceneOptionWithItsFieldsChecked) {
  const std::string base =
      "generator: {type: random, seed: 1, width: 10, height: 8, resolution: 0.05, boxes: 2,\n"
      "            circles: 2, min_start_goal_distance: 6}\n";
  const auto loaded = world::parseScene(
      base + "unseen_obstacles: {count: 2, min_size: 0.2, max_size: 0.4}\n", "u.yaml");
  ASSERT_TRUE(loaded.scene.unseen_obstacles);
  EXPECT_EQ(loaded.scene.unseen_obstacles->count, 2);
  EXPECT_EQ(loaded.scene.unseen_obstacles->max_size, 0.4);
  try {
    world::parseScene(base + "unseen_obstacles: {count: 2, min_size: 0.5, max_size: 0.4}\n",
                      "u.yaml");
    ADD_FAILURE() << "max_size below min_size was accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("max_size"), std::string::npos) << e.what();
  }
  EXPECT_THROW(world::parseScene(base + "unseen_obstacles: {count: -1}\n", "u.yaml"),
               core::InputError);
  EXPECT_THROW(world::parseScene(base + "unseen_obstacles: {cuont: 2}\n", "u.yaml"),
               core::InputError);
}

TEST(UnseenObstacles, TheOptionSurvivesASaveAndALoad) {
  test::TempDir dir;
  const auto loaded = world::parseScene(
      "generator: {type: random, seed: 1, width: 10, height: 8, resolution: 0.05, boxes: 2,\n"
      "            circles: 2, min_start_goal_distance: 6}\n"
      "unseen_obstacles: {count: 2, min_size: 0.25}\n",
      dir.path() / "u.yaml");
  const auto file = dir.path() / "s.yaml";
  world::saveScene(loaded.scene, file, loaded.map);
  const auto back = world::loadSceneFile(file);
  ASSERT_TRUE(back.scene.unseen_obstacles);
  EXPECT_EQ(back.scene.unseen_obstacles->count, 2);
  EXPECT_EQ(back.scene.unseen_obstacles->min_size, 0.25);
  EXPECT_EQ(back.scene.unseen_obstacles->keep_out, 1.5);
}
