#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "hybridnav/planning/grid_planner.hpp"
#include "hybridnav/planning/local_controller.hpp"
#include "hybridnav/planning/navigator.hpp"
#include "hybridnav/world/scene_io.hpp"
#include "hybridnav/world/scoring.hpp"
#include "test_support.hpp"

using namespace hybridnav;
using planning::MapMode;
using planning::Navigator;

namespace {

world::Scene officeScene() {
  return world::loadScene(test::sourcePath("data/scenes/office_01.yaml"));
}

world::SimulatorConfig scoringConfig() {
  world::SimulatorConfig c;
  c.collision_mode = world::CollisionMode::StopAndCount;
  return c;
}

}  // namespace

TEST(Navigator, AStarWithPurePursuitCrossesTheOffice) {
  const world::Scene scene = officeScene();
  world::Simulator sim(scene, scoringConfig());
  planning::GridPlanner astar(scene.grid, {.algorithm = planning::GridAlgorithm::ThetaStar});
  planning::PurePursuit pursuit;
  Navigator nav(astar, pursuit);
  const planning::NavigationResult r = nav.run(sim, 3);
  EXPECT_EQ(r.first_plan_status, planning::PlanStatus::Exact);
  EXPECT_TRUE(r.reached_goal);
  EXPECT_EQ(r.collisions, 0);
  // The executed path is scored independently by FCL; it agrees with the simulator.
  const world::TrajectoryScore s = world::scoreTrajectory(
      scene, r.trajectory, planning::pathLength(r.first_path), {}, r.agent_tracks);
  EXPECT_TRUE(s.goal_reached);
  EXPECT_EQ(s.collisions, 0);
  EXPECT_LT(s.length_ratio, 1.3);
}

TEST(Navigator, DwaCrossesTheOffice) {
  const world::Scene scene = officeScene();
  world::Simulator sim(scene, scoringConfig());
  planning::GridPlanner astar(scene.grid, {.algorithm = planning::GridAlgorithm::ThetaStar});
  planning::DwaConfig dc;
  dc.limits = scene.robot.limits;
  dc.robot_radius = scene.robot.footprint.radius;
  planning::Dwa dwa(dc);
  Navigator nav(astar, dwa);
  const planning::NavigationResult r = nav.run(sim, 3);
  EXPECT_TRUE(r.reached_goal);
  EXPECT_EQ(r.collisions, 0);
}

TEST(Navigator, UnknownMapBuildsTheBeliefWhileDriving) {
  const world::Scene scene = officeScene();
  world::Simulator sim(scene, scoringConfig());
  planning::GridPlanner astar(
      scene.grid, {.algorithm = planning::GridAlgorithm::ThetaStar, .unknown_is_free = true});
  planning::PurePursuit pursuit;
  planning::NavigatorConfig cfg;
  cfg.map_mode = MapMode::Unknown;
  Navigator nav(astar, pursuit, cfg);
  const planning::NavigationResult r = nav.run(sim, 3);
  EXPECT_TRUE(r.reached_goal);
  ASSERT_TRUE(r.belief.has_value());
  EXPECT_GT(r.belief->counts().free, 1000u);
  EXPECT_GT(r.belief->counts().unknown, 0u);
}
