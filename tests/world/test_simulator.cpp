#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "hybridnav/core/error.hpp"
#include "hybridnav/world/simulator.hpp"
#include "test_support.hpp"

using namespace hybridnav::world;
namespace core = hybridnav::core;

namespace {

/// A 10 x 4 m corridor at 0.05 m with border walls and a one-cell wall across at x = 6 m.
Scene corridorScene(bool thin_wall) {
  auto grid = hybridnav::test::walledGrid(200, 80, 0.05);
  if (thin_wall) hybridnav::test::wallAcross(*grid, 120);  // x in [6.00, 6.05)
  Scene s;
  s.name = "corridor";
  s.grid = grid;
  s.robot.footprint.radius = 0.2;
  s.robot.limits = {.v_min = 0.0, .v_max = 20.0, .w_max = 1.0, .a_max = 0.0, .alpha_max = 0.0};
  s.lidar.beams = 8;
  s.start = {1.0, 2.0, 0.0};
  s.goal = {9.0, 2.0, 0.0};
  s.goal_tolerance = 0.3;
  return s;
}

SimulatorConfig config(CollisionMode mode, std::string corruption = "") {
  SimulatorConfig c;
  c.dt = 0.1;
  c.collision_mode = mode;
  c.corruption = std::move(corruption);
  return c;
}

}  // namespace

TEST(Simulator, DrivesStraightAndReachesGoal) {
  Simulator sim(corridorScene(false), config(CollisionMode::EndEpisode));
  sim.reset(1);
  const StepResult* r = nullptr;
  int steps = 0;
  do {
    r = &sim.step({1.0, 0.0});
    ++steps;
  } while (!r->done && steps < 200);
  EXPECT_TRUE(r->reached_goal);
  EXPECT_FALSE(r->collided);
  EXPECT_NEAR(r->pose.x, 1.0 + 0.1 * steps, 1e-9);
  EXPECT_NEAR(r->time, 0.1 * steps, 1e-9);
  // 7.7 m to enter the 0.3 m goal disc at 1 m/s: step 77 or 78 depending on rounding.
  EXPECT_GE(steps, 77);
  EXPECT_LE(steps, 78);
}

TEST(Simulator, FastRobotCannotTunnelThroughAThinWall) {
  // 5 m/s at dt 0.1 is 0.5 m per step, ten times the wall's thickness.
  Simulator sim(corridorScene(true), config(CollisionMode::StopAndCount));
  sim.reset(0);
  for (int k = 0; k < 40; ++k) sim.step({5.0, 0.0});
  const StepResult& r = sim.state();
  EXPECT_LT(r.pose.x, 6.0 - 0.2 + 1e-6);  // stopped before the wall face, not past it
  EXPECT_GT(r.pose.x, 5.0);
  EXPECT_EQ(r.collisions, 1);  // one contact event while pushing into the wall
  EXPECT_FALSE(r.reached_goal);
}

TEST(Simulator, EndEpisodeModeStopsAtFirstContact) {
  Simulator sim(corridorScene(true), config(CollisionMode::EndEpisode));
  sim.reset(0);
  int steps = 0;
  while (!sim.state().done && steps < 100) {
    sim.step({5.0, 0.0});
    ++steps;
  }
  EXPECT_TRUE(sim.state().collided);
  EXPECT_TRUE(sim.state().done);
  EXPECT_EQ(steps, 10);  // 1 + 10 * 0.5 = 6.0 > 5.8: the tenth step touches the wall
}

TEST(Simulator, ScanSeesTheWallAhead) {
  Simulator sim(corridorScene(true));
  const StepResult& r = sim.reset(0);
  ASSERT_EQ(r.clean_scan.size(), 8u);
  // 8 beams over 360 deg start at -pi: beam 4 points straight ahead (+x).
  EXPECT_NEAR(r.clean_scan[4], 5.0, 1e-4);
  EXPECT_NEAR(r.clean_scan[6], 2.0 - 0.05, 1e-4);  // +y wall: row 79 starts at y = 3.95
}

TEST(Simulator, SameSeedSameEpisode) {
  Scene s = corridorScene(false);
  AgentSpec walker;
  walker.kind = AgentKind::Pedestrian;
  walker.position = {5.0, 2.0};
  s.agents.push_back(walker);
  const SimulatorConfig cfg =
      config(CollisionMode::EndEpisode, "sectors:k=2,width=40deg+noise:sigma=0.05");
  Simulator a(s, cfg), b(s, cfg);
  a.reset(42);
  b.reset(42);
  for (int k = 0; k < 30; ++k) {
    const Twist cmd{0.4, 0.3 * std::sin(0.2 * k)};
    const StepResult& ra = a.step(cmd);
    const StepResult& rb = b.step(cmd);
    ASSERT_EQ(ra.pose, rb.pose);
    ASSERT_EQ(ra.scan, rb.scan);
    ASSERT_EQ(ra.clean_scan, rb.clean_scan);
  }
  Simulator c(s, cfg);
  c.reset(43);
  c.step({0.4, 0.0});
  a.reset(42);
  a.step({0.4, 0.0});
  EXPECT_NE(a.state().scan, c.state().scan);  // another seed, another damage and noise
}

TEST(Simulator, RejectsNonFiniteCommand) {
  Simulator sim(corridorScene(false));
  sim.reset(0);
  EXPECT_THROW(sim.step({std::nan(""), 0.0}), core::InputError);
}
