// The navigator's perception step: tracks reach the controller, dead beams are filled from
// them, and a belief built while driving keeps moving people out.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "hybridnav/core/error.hpp"
#include "hybridnav/planning/grid_planner.hpp"
#include "hybridnav/planning/local_controller.hpp"
#include "hybridnav/planning/navigator.hpp"
#include "hybridnav/world/simulator.hpp"
#include "test_support.hpp"

using namespace hybridnav;

namespace {

/// A 12 m x 8 m walled room crossed along y = 4; a patrol walks across the way at x = 6.
world::Scene patrolScene() {
  world::Scene scene;
  scene.name = "patrol";
  scene.grid = test::walledGrid(240, 160, 0.05);
  scene.start = {1.5, 4.0, 0.0};
  scene.goal = {10.5, 4.0, 0.0};
  scene.time_limit = 60.0;
  world::AgentSpec patrol;
  patrol.kind = world::AgentKind::Patrol;
  patrol.position = {6.0, 1.0};
  patrol.waypoints = {{6.0, 1.0}, {6.0, 7.0}};
  patrol.speed = 0.8;
  scene.agents.push_back(patrol);
  return scene;
}

/// Dwa that also records what the navigator hands it.
class Spy final : public planning::LocalController {
 public:
  explicit Spy(planning::DwaConfig config) : dwa_(config) {}
  world::Twist command(const planning::Observation& o) override {
    most_tracks = std::max(most_tracks, o.tracks.size());
    for (std::size_t k = 0; k < o.scan.size(); ++k) dead_seen += o.scan[k] == 0.0f;
    return dwa_.command(o);
  }
  std::string name() const override { return "spy"; }
  std::size_t most_tracks = 0;
  long dead_seen = 0;

 private:
  planning::Dwa dwa_;
};

struct Outcome {
  planning::NavigationResult result;
  std::size_t most_tracks;
  long dead_seen;
};

Outcome drive(const world::Scene& scene, planning::NavigatorConfig nc,
              const std::string& corruption) {
  world::SimulatorConfig sc;
  sc.collision_mode = world::CollisionMode::StopAndCount;
  sc.corruption = corruption;
  world::Simulator sim(scene, sc);
  planning::GridPlanner planner(
      scene.grid, {.algorithm = planning::GridAlgorithm::ThetaStar, .unknown_is_free = true});
  planning::DwaConfig dc;
  dc.limits = scene.robot.limits;
  dc.robot_radius = scene.robot.footprint.radius;
  Spy spy(dc);
  planning::Navigator nav(planner, spy, nc);
  Outcome run{nav.run(sim, 3), 0, 0};
  run.most_tracks = spy.most_tracks;
  run.dead_seen = spy.dead_seen;
  return run;
}

}  // namespace

TEST(NavigatorTracking, TracksReachTheControllerAndTheSwitchTurnsThemOff) {
  const world::Scene scene = patrolScene();
  planning::NavigatorConfig nc;
  const Outcome clean = drive(scene, nc, "");
  EXPECT_TRUE(clean.result.reached_goal);
  EXPECT_EQ(clean.result.collisions, 0);
  EXPECT_EQ(clean.most_tracks, 1u);  // the patrol, nothing else
  const std::string damage = "sectors:fraction=25%,k=2";
  const Outcome damaged = drive(scene, nc, damage);
  EXPECT_EQ(damaged.most_tracks, 1u);
  EXPECT_EQ(damaged.dead_seen, 0);  // dead beams filled from the map and the track
  nc.track_obstacles = false;
  const Outcome off = drive(scene, nc, damage);
  EXPECT_EQ(off.most_tracks, 0u);
  EXPECT_EQ(off.dead_seen, 0);
  nc.fill_dead_beams = false;
  EXPECT_GT(drive(scene, nc, damage).dead_seen, 0);
  nc.perception.tracker.gate = 0.0;
  EXPECT_THROW(drive(scene, nc, ""), core::InputError);
}

TEST(NavigatorTracking, ABeliefBuiltWhileDrivingKeepsTheMovingPersonOut) {
  const world::Scene scene = patrolScene();
  // The most occupied belief cells on open floor near the patrol's route at any step: the
  // trail the person leaves in the map until later scans clear it.
  const auto worst_trail = [&](bool track) {
    world::SimulatorConfig sc;
    sc.collision_mode = world::CollisionMode::StopAndCount;
    world::Simulator sim(scene, sc);
    planning::GridPlanner planner(
        scene.grid, {.algorithm = planning::GridAlgorithm::ThetaStar, .unknown_is_free = true});
    planning::DwaConfig dc;
    dc.robot_radius = scene.robot.footprint.radius;
    planning::Dwa dwa(dc);
    planning::NavigatorConfig nc;
    nc.map_mode = planning::MapMode::Unknown;
    nc.track_obstacles = track;
    planning::NavigationSession session(planner, dwa, nc, sim, 3);
    int worst = 0;
    session.driveTo(scene.goal, 1e300, [&] {
      const world::OccupancyGrid& belief = session.belief()->grid();
      int cells = 0;
      for (int j = 10; j < 150; ++j)
        for (int i = 100; i < 140; ++i)
          cells += belief.at(i, j) == world::CellState::Occupied &&
                   scene.grid->at(i, j) == world::CellState::Free;
      worst = std::max(worst, cells);
      return false;
    });
    EXPECT_TRUE(session.state().reached_goal) << "tracking " << track;
    return worst;
  };
  const int with = worst_trail(true), without = worst_trail(false);
  std::printf("person's trail in the belief: at most %d cells with tracking, %d without\n", with,
              without);
  EXPECT_EQ(with, 0);
  EXPECT_GT(without, 5);
}
