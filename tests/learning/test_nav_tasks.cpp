// NavEnv's tasks mode: validation, task selection, start jitter, hard starts, end-to-end
// targets and obstacles the global plan does not know.
#include <gtest/gtest.h>

#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/envs/env_registry.hpp"
#include "hybridnav/learning/envs/nav_env.hpp"
#include "hybridnav/world/generators.hpp"
#include "hybridnav/world/simulator.hpp"

using namespace hybridnav;
using learning::NavEnv;

namespace {

/// An empty 10 x 10 m room; two tasks across it.
std::string tasksYaml(const std::string& goals_extra, const std::string& env_extra = "") {
  return R"(type: navigation
observation: {bins: 12}
max_steps: 300
goals:
  mode: tasks
  tasks:
    - {name: south-north, start: [5.0, 1.5, 1.5708], goal: [5.0, 8.5], hard_start: [5.0, 1.0, -1.5708]}
    - {name: west-east, start: [1.5, 5.0, 0.0], goal: [8.5, 5.0]}
)" + goals_extra +
         env_extra +
         R"(stages:
  - scenes:
      - generator: {type: random, seed: 3, width: 10, height: 10, resolution: 0.05, boxes: 0,
                    circles: 0, min_start_goal_distance: 3}
        robot: {footprint: circle, radius: 0.2}
        lidar: {beams: 36, fov_deg: 360, min_range: 0.1, max_range: 6.0}
)";
}

NavEnv makeEnv(const std::string& yaml) {
  return NavEnv(learning::parseNavEnvConfig(yaml, "."));
}

}  // namespace

TEST(NavTasks, EpisodesFollowTheSelectedTaskWithinTheJitter) {
  NavEnv env = makeEnv(tasksYaml("  start_jitter: 0.4\n  yaw_jitter: 0.3\n"));
  EXPECT_EQ(env.tasks(), 2);
  env.selectTask(1);
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    env.reset(seed);
    EXPECT_EQ(env.currentTask(), 1);
    EXPECT_LE(world::distance(env.pose().position(), {1.5, 5.0}), 0.4 + 1e-9);
    EXPECT_LE(std::abs(world::wrapAngle(env.pose().theta)), 0.3 + 1e-9);
    EXPECT_EQ(env.goal().position(), (world::Vec2{8.5, 5.0}));
  }
  env.selectTask(-1);  // a uniform draw: both tasks come up
  int seen[2] = {0, 0};
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    env.reset(seed);
    ++seen[env.currentTask()];
  }
  EXPECT_GT(seen[0], 5);
  EXPECT_GT(seen[1], 5);
  EXPECT_THROW(env.selectTask(2), core::InputError);
}

TEST(NavTasks, HardStartsAndEndToEndTargets) {
  NavEnv hard =
      makeEnv(tasksYaml("  hard_starts: true\n  task: 0\n  start_jitter: 0\n"
                        "  yaw_jitter: 0\n"));
  hard.reset(3);
  EXPECT_EQ(hard.pose().position(), (world::Vec2{5.0, 1.0}));
  EXPECT_NEAR(hard.pose().theta, -1.5708, 1e-9);  // facing away from the goal

  NavEnv path = makeEnv(tasksYaml("  task: 0\n  spacing: 1.0\n"));
  path.reset(3);
  EXPECT_GE(path.waypoints().size(), 7u);  // about 7 m at 1 m spacing
  NavEnv e2e = makeEnv(tasksYaml("  task: 0\n  local_target: goal\n"));
  e2e.reset(3);
  ASSERT_EQ(e2e.waypoints().size(), 2u);  // the start and the goal: nothing in between
  EXPECT_EQ(e2e.waypoints().back().position(), (world::Vec2{5.0, 8.5}));
}

TEST(NavTasks, UnseenObstaclesLieOnThePathAwayFromStartAndGoalAndLeaveItPassable) {
  NavEnv env = makeEnv(tasksYaml("  task: 0\n", "unseen_obstacles: {count: 3, keep_clear: 1.5}\n"));
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    env.reset(seed);
    const world::Scene& scene = env.simulator().scene();
    ASSERT_EQ(scene.shapes.size(), 3u) << seed;
    world::OccupancyGrid grid = *scene.grid;
    for (const world::Shape& s : scene.shapes) {
      const auto& c = std::get<world::Circle>(s);
      // Within 0.3 m of the straight start-goal line (the path in an empty room), clear of
      // the ends, and the room is still crossable for the robot.
      EXPECT_LE(std::abs(c.center.x - 5.0), 0.3 + 0.4 + 1e-9);
      EXPECT_GT(world::distance(c.center, env.goal().position()), 1.5 - 0.3 - 1e-9);
      for (int j = 0; j < grid.height(); ++j)
        for (int i = 0; i < grid.width(); ++i)
          if (world::distance(grid.cellCenter(i, j), c.center) <= c.radius)
            grid.set(i, j, world::CellState::Occupied);
    }
    EXPECT_TRUE(world::connected(grid, env.pose().position(), env.goal().position(), 0.2));
  }
}

TEST(NavTasks, TasksThatDoNotFitTheLayoutAreRefusedByName) {
  const std::string bad = R"(type: navigation
observation: {bins: 12}
goals:
  mode: tasks
  tasks:
    - {name: ok, start: [5.0, 1.5, 0], goal: [5.0, 8.5]}
    - {name: outside, start: [5.0, 1.5, 0], goal: [50.0, 8.5]}
stages:
  - scenes:
      - generator: {type: random, seed: 3, width: 10, height: 10, resolution: 0.05, boxes: 0,
                    circles: 0, min_start_goal_distance: 3}
        lidar: {beams: 36, fov_deg: 360, min_range: 0.1, max_range: 6.0}
)";
  try {
    makeEnv(bad);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("env.goals.tasks[1] (outside): the goal"),
              std::string::npos)
        << e.what();
  }
  std::string no_tasks = bad.substr(0, bad.find("  tasks:")) + bad.substr(bad.find("stages:"));
  EXPECT_THROW(makeEnv(no_tasks), core::InputError);
}
