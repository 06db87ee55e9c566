// DWA with tracks against a person crossing in front of the robot, in the real simulator.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <utility>
#include <vector>

#include "hybridnav/core/error.hpp"
#include "hybridnav/planning/grid_planner.hpp"
#include "hybridnav/planning/local_controller.hpp"
#include "hybridnav/planning/navigator.hpp"
#include "hybridnav/world/simulator.hpp"
#include "test_support.hpp"

using namespace hybridnav;

namespace {

/// A 12 m x 8 m walled room; the robot crosses it along y = 4 while a person walks across
/// its path at x = crossing (a constant-velocity agent, bouncing between the long walls).
world::Scene crossingScene(double crossing, double start_y, double speed) {
  world::Scene scene;
  scene.name = "crossing";
  scene.grid = test::walledGrid(240, 160, 0.05);
  scene.start = {1.5, 4.0, 0.0};
  scene.goal = {10.5, 4.0, 0.0};
  scene.time_limit = 60.0;
  world::AgentSpec person;
  person.kind = world::AgentKind::ConstantVelocity;
  person.position = {crossing, start_y};
  person.velocity = {0.0, speed};
  scene.agents.push_back(person);
  return scene;
}

planning::NavigationResult drive(const world::Scene& scene, bool track) {
  world::SimulatorConfig sc;
  sc.collision_mode = world::CollisionMode::StopAndCount;
  world::Simulator sim(scene, sc);
  planning::GridPlanner planner(scene.grid, {.algorithm = planning::GridAlgorithm::ThetaStar});
  planning::DwaConfig dc;
  dc.limits = scene.robot.limits;
  dc.robot_radius = scene.robot.footprint.radius;
  planning::Dwa dwa(dc);
  planning::NavigatorConfig nc;
  nc.track_obstacles = track;
  planning::Navigator nav(planner, dwa, nc);
  return nav.run(sim, 1);
}

}  // namespace

TEST(DwaTracks, YieldsToATrackAboutToCrossAndNotToOneWalkingAway) {
  planning::DwaConfig dc;
  planning::Dwa dwa(dc);
  const std::vector<float> scan(360, 10.0f);  // open space
  planning::Observation o;
  o.pose = {2.0, 1.0, 0.5};
  o.twist = {0.5, 0.0};
  o.scan = scan;
  o.waypoint = {2.0 + 3.0 * std::cos(0.5), 1.0 + 3.0 * std::sin(0.5), 0.5};
  o.goal = o.waypoint;
  const world::Twist free = dwa.command(o);
  EXPECT_GT(free.v, 0.45);
  EXPECT_NEAR(free.w, 0.0, 0.15);
  // A person 1.5 m to the right of the point 1 m ahead, walking left at 1 m/s: the robot
  // would be there when the person is.
  const auto track = [&](world::Vec2 ahead_left, world::Vec2 velocity_local) {
    mapping::Track t;
    t.position = o.pose.transform(ahead_left);
    const double c = std::cos(o.pose.theta), s = std::sin(o.pose.theta);
    t.velocity = {c * velocity_local.x - s * velocity_local.y,
                  s * velocity_local.x + c * velocity_local.y};
    t.radius = 0.25;
    t.confirmed = true;
    return t;
  };
  const mapping::Track crossing = track({1.0, -1.5}, {0.0, 1.0});
  o.tracks = std::span(&crossing, 1);
  const world::Twist yielding = dwa.command(o);
  EXPECT_LT(yielding.v, free.v - 0.05);
  // The same person walking away along the robot's way is no reason to slow down.
  const mapping::Track leading = track({1.2, 0.0}, {1.0, 0.0});
  o.tracks = std::span(&leading, 1);
  EXPECT_EQ(dwa.command(o), free);
  // No tracks: the classical DWA exactly.
  o.tracks = {};
  EXPECT_EQ(dwa.command(o), free);
  planning::DwaConfig bad;
  bad.track_horizon = -1.0;
  EXPECT_THROW(planning::Dwa{bad}, core::InputError);
}

TEST(DwaTracks, APersonCrossingInFrontCollidesWithoutTracksAndNotWithThem) {
  // A person pacing across the robot's way at 1 m/s, met at different phases (crossing
  // point, start). Over the grid x in {3, 5, 7} x start in {0.5, 1.5, 2.5, 3.0, 3.5} the plain
  // DWA collides in 5 of 15 runs and the DWA with tracks in none; these six are the five and
  // the run that needs the end-pose check (the person comes back after bouncing off a wall).
  const std::vector<std::pair<double, double>> runs = {{3.0, 0.5}, {5.0, 1.5}, {5.0, 2.5},
                                                       {5.0, 3.0}, {7.0, 3.5}, {7.0, 2.5}};
  int plain_collisions = 0, tracked_collisions = 0;
  double plain_time = 0.0, tracked_time = 0.0;
  for (const auto& [x, y0] : runs) {
    const world::Scene scene = crossingScene(x, y0, 1.0);
    const planning::NavigationResult plain = drive(scene, false), tracked = drive(scene, true);
    EXPECT_TRUE(plain.reached_goal);
    EXPECT_TRUE(tracked.reached_goal) << "x = " << x << ", start " << y0;
    EXPECT_EQ(tracked.collisions, 0) << "x = " << x << ", start " << y0;
    plain_collisions += plain.collisions > 0;
    tracked_collisions += tracked.collisions > 0;
    plain_time += plain.trajectory.back().t;
    tracked_time += tracked.trajectory.back().t;
  }
  std::printf(
      "crossing person: DWA collides in %d of %zu runs, DWA with tracks in %d (mean time "
      "%.1f s vs %.1f s)\n",
      plain_collisions, runs.size(), tracked_collisions, plain_time / runs.size(),
      tracked_time / runs.size());
  EXPECT_GE(plain_collisions, 4);
  EXPECT_EQ(tracked_collisions, 0);
}
