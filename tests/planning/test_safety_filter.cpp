// SafetyFilter: a controller driving into a wall is stopped short of it, a safe command
// passes unchanged, and the rectangle footprint is checked as a rectangle.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "hybridnav/core/error.hpp"
#include "hybridnav/planning/safety_filter.hpp"
#include "hybridnav/world/robot_profile.hpp"
#include "hybridnav/world/simulator.hpp"
#include "test_support.hpp"

using namespace hybridnav;
using planning::Observation;
using planning::SafetyFilter;

namespace {

/// Drives at a fixed twist whatever it sees.
class Blind final : public planning::LocalController {
 public:
  explicit Blind(world::Twist t) : t_(t) {}
  world::Twist command(const Observation&) override { return t_; }
  std::string name() const override { return "blind"; }

 private:
  world::Twist t_;
};

/// A 6 x 4 m room with a wall across it at x = 3 m; the robot starts at x = 1 facing it.
world::Scene wallScene(const world::RobotProfile& profile) {
  auto grid = test::walledGrid(120, 80, 0.05);
  test::wallAcross(*grid, 60);
  world::Scene s;
  s.grid = grid;
  s.robot = profile.robot;
  s.lidar = profile.lidar;
  s.lidar.max_range = 10.0;
  s.start = {1.0, 2.0, 0.0};
  s.goal = {5.0, 2.0, 0.0};
  s.time_limit = 10.0;
  return s;
}

int collisionsDriving(planning::LocalController& c, const world::Scene& scene, double* x_end) {
  world::SimulatorConfig sc;
  sc.collision_mode = world::CollisionMode::StopAndCount;
  world::Simulator sim(scene, sc);
  const world::StepResult* st = &sim.reset(1);
  for (int k = 0; k < 60 && !st->done; ++k) {
    Observation o;
    o.pose = st->pose;
    o.twist = st->twist;
    o.scan = st->scan;
    o.lidar = scene.lidar;
    st = &sim.step(c.command(o));
  }
  *x_end = st->pose.x;
  return st->collisions;
}

}  // namespace

TEST(SafetyFilter, StopsABlindControllerShortOfTheWall) {
  for (const char* robot : {"disc", "jackal"}) {
    const world::RobotProfile& p = world::robotProfile(robot);
    const world::Scene scene = wallScene(p);
    Blind blind({p.robot.limits.v_max, 0.0});
    double x = 0.0;
    EXPECT_GE(collisionsDriving(blind, scene, &x), 1) << robot;  // without the filter: a hit
    SafetyFilter filtered(std::make_unique<Blind>(world::Twist{p.robot.limits.v_max, 0.0}),
                          p.robot);
    EXPECT_EQ(collisionsDriving(filtered, scene, &x), 0) << robot;
    EXPECT_GT(filtered.interventions(), 0);
    // It stopped near the wall (x = 3 m minus half a cell, minus the footprint's front).
    const double front = p.robot.footprint.kind == world::Footprint::Kind::Circle
                             ? p.robot.footprint.radius
                             : 0.5 * p.robot.footprint.length;
    EXPECT_LT(x, 2.975 - front) << robot;
    EXPECT_GT(x, 2.975 - front - 0.5) << robot;
  }
}

TEST(SafetyFilter, ASafeCommandPassesUnchanged) {
  const world::RobotProfile& p = world::robotProfile("jackal");
  SafetyFilter f(std::make_unique<Blind>(world::Twist{0.3, 0.4}), p.robot);
  Observation o;
  o.lidar = p.lidar;
  std::vector<float> scan(static_cast<std::size_t>(p.lidar.beams), 25.0f);  // far walls only
  o.scan = scan;
  const world::Twist t = f.command(o);
  EXPECT_EQ(t.v, 0.3);
  EXPECT_EQ(t.w, 0.4);
  EXPECT_EQ(f.interventions(), 0);
}

TEST(SafetyFilter, TheRectangleIsCheckedAsARectangle) {
  // A return 0.18 m to the left of the Jackal's centre lies inside its 0.33 m width (+3 cm
  // margin) even standing still; one 0.30 m ahead lies outside its 0.42 m length (+3 cm) and
  // outside reach of a standstill, but inside its 0.268 m bounding circle + margin.
  const world::RobotProfile& p = world::robotProfile("jackal");
  SafetyFilter f(std::make_unique<Blind>(world::Twist{0.0, 0.0}), p.robot);
  Observation o;
  o.lidar.beams = 4;
  o.lidar.fov = 2.0 * world::kPi;  // beams at -180, -90, 0, 90 degrees
  o.lidar.max_range = 10.0;
  std::vector<float> ahead{10.0f, 10.0f, 0.30f, 10.0f};
  o.scan = ahead;
  EXPECT_TRUE(f.safe(o, {0.0, 0.0}));
  EXPECT_FALSE(f.safe(o, {1.0, 0.0}));  // driving into it is not
  std::vector<float> left{10.0f, 10.0f, 10.0f, 0.18f};
  o.scan = left;
  EXPECT_FALSE(f.safe(o, {0.0, 0.0}));
  EXPECT_THROW(SafetyFilter(nullptr, p.robot), core::InputError);
}

// A person 1.5 m ahead and 1.5 m to the left walks across the path at 1.5 m/s. Driving on at
// 1.5 m/s puts robot and person at (1.5, 0) together after 1 s; with the track horizon at 0.5 s
// they are still 0.75 m apart then (no veto); at 1.2 s the filter sees the meeting.
TEST(SafetyFilter, ATrackedPersonCrossingThePathVetoesTheCommand) {
  const world::RobotProfile& p = world::robotProfile("disc");
  world::RobotSpec robot = p.robot;
  robot.limits.v_max = 2.0;
  robot.limits.a_max = 10.0;
  const std::vector<float> scan(p.lidar.beams, 0.0f);  // the scan shows nothing
  mapping::Track person;
  person.position = {1.5, 1.5};
  person.velocity = {0.0, -1.5};
  person.radius = 0.25;
  person.confirmed = true;
  const std::vector<mapping::Track> tracks{person};
  Observation o;
  o.pose = {0.0, 0.0, 0.0};
  o.twist = {1.5, 0.0};
  o.scan = scan;
  o.lidar = p.lidar;
  const world::Twist ahead{1.5, 0.0};
  planning::SafetyFilterConfig cfg;
  cfg.horizon = 1.2;
  cfg.track_horizon = 1.2;
  SafetyFilter filter(std::make_unique<Blind>(ahead), robot, cfg);
  EXPECT_TRUE(filter.safe(o, ahead));  // no tracks: nothing in the way
  o.tracks = tracks;
  EXPECT_FALSE(filter.safe(o, ahead));
  const world::Twist sent = filter.command(o);
  EXPECT_EQ(filter.interventions(), 1);
  EXPECT_TRUE(filter.safe(o, sent));
  cfg.horizon = 0.5;
  cfg.track_horizon = 0.5;
  SafetyFilter short_sighted(std::make_unique<Blind>(ahead), robot, cfg);
  EXPECT_TRUE(short_sighted.safe(o, ahead));
}

TEST(SafetyFilter, ARobotThatCannotBrakeInTimeEndsItsCheckAndStandsStill) {
  // a_max = 1e-12 makes braking from 0.3 m/s take 3e11 s: the forward check is bounded
  // (kMaxRolloutSteps), such a command is not proven safe, and the filter answers at once
  // with the one command whose check ends: standing still.
  world::RobotProfile p = world::robotProfile("jackal");
  p.robot.limits.a_max = 1e-12;
  SafetyFilter f(std::make_unique<Blind>(world::Twist{0.3, 0.0}), p.robot);
  Observation o;
  o.lidar = p.lidar;
  std::vector<float> scan(static_cast<std::size_t>(p.lidar.beams), 25.0f);
  o.scan = scan;
  const world::Twist t = f.command(o);
  EXPECT_EQ(t.v, 0.0);
  EXPECT_EQ(f.interventions(), 1);
}
