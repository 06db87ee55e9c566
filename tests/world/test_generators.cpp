#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "hybridnav/core/error.hpp"
#include "hybridnav/core/random.hpp"
#include "hybridnav/world/generators.hpp"
#include "world/independent_checks.hpp"

using namespace hybridnav::world;
using namespace hybridnav::test;
namespace core = hybridnav::core;

namespace {

constexpr int kSeeds = 40;

const std::vector<std::string> kGenerators{"random", "maze", "office", "warehouse", "cave"};

const std::vector<Scene>& scenesOf(const std::string& name) {
  static std::map<std::string, std::vector<Scene>> cache;
  auto& v = cache[name];
  if (v.empty())
    for (int s = 0; s < kSeeds; ++s) v.push_back(generateScene(*defaultGeneratorConfig(name), s));
  return v;
}

bool borderOccupied(const OccupancyGrid& g) {
  for (int i = 0; i < g.width(); ++i)
    if (g.isFree(i, 0) || g.isFree(i, g.height() - 1)) return false;
  for (int j = 0; j < g.height(); ++j)
    if (g.isFree(0, j) || g.isFree(g.width() - 1, j)) return false;
  return true;
}

class EveryGenerator : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(EveryGenerator, StartAndGoalAreFreeWithClearanceAndFarApart) {
  const GeneratorConfig config = *defaultGeneratorConfig(GetParam());
  const PlacementConfig& p = placementOf(config);
  for (const Scene& s : scenesOf(GetParam())) {
    const double needed = s.robot.footprint.boundingRadius() + p.clearance_margin;
    EXPECT_GE(bruteClearance(*s.grid, s.start.position()), needed - 1e-9) << s.name;
    EXPECT_GE(bruteClearance(*s.grid, s.goal.position()), needed - 1e-9) << s.name;
    EXPECT_GE(distance(s.start.position(), s.goal.position()), p.min_start_goal_distance) << s.name;
  }
}

TEST_P(EveryGenerator, StartAndGoalConnectedByIndependentFloodFill) {
  for (const Scene& s : scenesOf(GetParam())) {
    const double r = s.robot.footprint.boundingRadius();
    Components comp(*s.grid, r);
    const int a = comp.label(s.start.position()), b = comp.label(s.goal.position());
    EXPECT_GE(a, 0) << s.name;
    EXPECT_EQ(a, b) << s.name;
    EXPECT_TRUE(connected(*s.grid, s.start.position(), s.goal.position(), r)) << s.name;
  }
}

TEST_P(EveryGenerator, BorderWallsSurroundTheMap) {
  for (const Scene& s : scenesOf(GetParam())) {
    EXPECT_TRUE(borderOccupied(*s.grid)) << s.name;
    EXPECT_EQ(s.grid->origin(), (Vec2{0.0, 0.0}));
    EXPECT_TRUE(s.shapes.empty());  // everything is rasterised
  }
}

TEST_P(EveryGenerator, SameSeedGivesTheSameScene) {
  const GeneratorConfig config = *defaultGeneratorConfig(GetParam());
  for (int seed : {0, 7, 123456789}) {
    const Scene a = generateScene(config, seed), b = generateScene(config, seed);
    EXPECT_EQ(*a.grid, *b.grid);
    EXPECT_EQ(a.start, b.start);
    EXPECT_EQ(a.goal, b.goal);
    EXPECT_EQ(a.name, b.name);
  }
}

TEST_P(EveryGenerator, DifferentSeedsGiveDifferentGrids) {
  const auto& scenes = scenesOf(GetParam());
  for (std::size_t a = 0; a < 10; ++a)
    for (std::size_t b = a + 1; b < 10; ++b)
      EXPECT_NE(*scenes[a].grid, *scenes[b].grid) << "seeds " << a << " and " << b;
}

TEST_P(EveryGenerator, StartYawPointsAtTheGoalOrIsRandom) {
  GeneratorConfig config = *defaultGeneratorConfig(GetParam());
  const Scene toward = generateScene(config, 3);
  const Vec2 d = toward.goal.position() - toward.start.position();
  EXPECT_NEAR(toward.start.theta, std::atan2(d.y, d.x), 1e-12);
  placementOf(config).start_yaw = StartYaw::Random;
  int aligned = 0;
  for (int seed = 0; seed < 10; ++seed) {
    const Scene s = generateScene(config, seed);
    const Vec2 e = s.goal.position() - s.start.position();
    if (std::abs(wrapAngle(s.start.theta - std::atan2(e.y, e.x))) < 1e-6) ++aligned;
    EXPECT_GT(s.start.theta, -kPi);
    EXPECT_LE(s.start.theta, kPi);
  }
  EXPECT_EQ(aligned, 0);
}

TEST_P(EveryGenerator, AgentsStartInFreeSpaceAwayFromRobotAndPatrolsAreClear) {
  GeneratorConfig config = *defaultGeneratorConfig(GetParam());
  PlacementConfig& p = placementOf(config);
  p.pedestrians = 5;
  p.patrols = 2;
  if (GetParam() == "cave") {  // the BARN field is too small for a crowd of this size
    p.pedestrians = 2;
    p.patrols = 1;
    p.agent_radius = 0.15;
    p.min_patrol_length = 0.5;
    p.agent_keep_out = 0.3;
  }
  for (int seed = 0; seed < 5; ++seed) {
    const Scene s = generateScene(config, seed);
    const double r = s.robot.footprint.boundingRadius();
    ASSERT_EQ(s.agents.size(), static_cast<std::size_t>(p.pedestrians + p.patrols));
    Components robot_space(*s.grid, r);
    const int start_label = robot_space.label(s.start.position());
    for (std::size_t k = 0; k < s.agents.size(); ++k) {
      const AgentSpec& a = s.agents[k];
      EXPECT_EQ(a.kind, k < static_cast<std::size_t>(p.pedestrians) ? AgentKind::Pedestrian
                                                                    : AgentKind::Patrol);
      EXPECT_DOUBLE_EQ(a.radius, p.agent_radius);
      EXPECT_GE(bruteClearance(*s.grid, a.position), a.radius);
      EXPECT_GE(distance(a.position, s.start.position()), r + a.radius + p.agent_keep_out);
      EXPECT_GE(distance(a.position, s.goal.position()), r + a.radius + p.agent_keep_out);
      EXPECT_EQ(robot_space.label(a.position), start_label);
      for (std::size_t m = 0; m < k; ++m)
        EXPECT_GE(distance(a.position, s.agents[m].position), 2.0 * a.radius);
      if (a.kind == AgentKind::Patrol) {
        ASSERT_EQ(a.waypoints.size(), 2u);
        EXPECT_EQ(a.waypoints[0], a.position);
        const double len = distance(a.waypoints[0], a.waypoints[1]);
        EXPECT_GE(len, p.min_patrol_length);
        EXPECT_LE(len, p.max_patrol_length);
        EXPECT_DOUBLE_EQ(a.speed, p.patrol_speed);
        for (int t = 0; t <= 20; ++t) {
          const Vec2 q = a.waypoints[0] + (t / 20.0) * (a.waypoints[1] - a.waypoints[0]);
          EXPECT_GE(bruteClearance(*s.grid, q), a.radius);
        }
      } else {
        EXPECT_DOUBLE_EQ(a.speed, p.pedestrian_speed);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Generators, EveryGenerator, ::testing::ValuesIn(kGenerators),
                         [](const auto& info) { return info.param; });

TEST(Generators, NamesMatchTheirDefaultConfigs) {
  for (const std::string& name : kGenerators) {
    const auto config = defaultGeneratorConfig(name);
    ASSERT_TRUE(config.has_value()) << name;
    EXPECT_EQ(generatorName(*config), name);
  }
  EXPECT_FALSE(defaultGeneratorConfig("forest").has_value());
}

// ---- Bad input ----

namespace {

template <class Config>
std::string errorOf(const Config& config, RobotSpec robot = {}) {
  try {
    generateScene(config, 0, robot);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(Generators, BadConfigNamesTheField) {
  using ::testing::HasSubstr;
  RandomObstaclesConfig random;
  random.min_size = 2.0;
  EXPECT_THAT(errorOf(random), HasSubstr("random.min_size"));
  random = {};
  random.resolution = -0.05;
  EXPECT_THAT(errorOf(random), HasSubstr("random.resolution"));
  random = {};
  random.width = std::nan("");
  EXPECT_THAT(errorOf(random), HasSubstr("random.width"));
  random = {};
  random.placement.max_attempts = 0;
  EXPECT_THAT(errorOf(random), HasSubstr("random.max_attempts"));

  MazeConfig maze;
  maze.braid = 1.5;
  EXPECT_THAT(errorOf(maze), HasSubstr("maze.braid"));
  maze = {};
  maze.cols = 0;
  EXPECT_THAT(errorOf(maze), HasSubstr("maze.cols"));
  maze = {};
  maze.corridor_width = 0.5;  // a 0.2 m robot with a 0.1 m margin needs 0.6 m
  EXPECT_THAT(errorOf(maze), HasSubstr("maze.corridor_width"));

  OfficeConfig office;
  office.door_width = 0.5;
  EXPECT_THAT(errorOf(office), HasSubstr("office.door_width"));
  office = {};
  office.max_rooms_per_side = 1;
  EXPECT_THAT(errorOf(office), HasSubstr("office.max_rooms_per_side"));
  office = {};
  office.min_rooms_per_side = office.max_rooms_per_side = 7;
  EXPECT_THAT(errorOf(office), HasSubstr("office.min_rooms_per_side"));
  office = {};
  office.corridor_width = 13.0;
  EXPECT_THAT(errorOf(office), HasSubstr("office.corridor_width"));

  WarehouseConfig warehouse;
  warehouse.aisle_width = 0.3;
  EXPECT_THAT(errorOf(warehouse), HasSubstr("warehouse.aisle_width"));
  warehouse = {};
  warehouse.shelf_rows = 0;
  EXPECT_THAT(errorOf(warehouse), HasSubstr("warehouse.shelf_rows"));

  CaveConfig cave;
  cave.fill = -0.1;
  EXPECT_THAT(errorOf(cave), HasSubstr("cave.fill"));
  cave = {};
  cave.birth_threshold = 10;
  EXPECT_THAT(errorOf(cave), HasSubstr("cave.birth_threshold"));
  cave = {};
  cave.placement.agent_radius = 0.0;
  EXPECT_THAT(errorOf(cave), HasSubstr("cave.agent_radius"));

  RobotSpec robot;
  robot.footprint.radius = -1.0;
  EXPECT_THAT(errorOf(CaveConfig{}, robot), HasSubstr("robot.radius"));
}

TEST(Generators, InfeasibleConfigThrowsAfterMaxAttempts) {
  CaveConfig cave;
  cave.fill = 0.9;
  cave.placement.max_attempts = 3;
  EXPECT_THAT(errorOf(cave), ::testing::HasSubstr("no draw out of 3"));
  RandomObstaclesConfig random;
  random.placement.min_start_goal_distance = 20.0;  // longer than the 10 m x 10 m diagonal
  random.placement.max_attempts = 2;
  EXPECT_THAT(errorOf(random),
              ::testing::HasSubstr("min_start_goal_distance 20 m exceeds 14.07"));  // at once
}

TEST(Placement, AStartGoalDistanceLongerThanTheMapFailsOnTheFirstDraw) {
  // Found by fuzzing a scene: 73 m in a 20 x 14 m hall made every one of 50 draws search
  // 16 starts against every free cell before giving up.
  RandomObstaclesConfig c;
  c.width = 20.0;
  c.height = 14.0;
  c.placement.min_start_goal_distance = 73.0;
  const double reach = std::hypot(399.0, 279.0) * 0.05;  // outermost cell centres, 400 x 280
  try {
    generateScene(c, 4);
    ADD_FAILURE() << "placed a start and goal 73 m apart";
  } catch (const core::InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("min_start_goal_distance 73 m exceeds " +
                                               std::to_string(reach).substr(0, 5)));
  }
  c.placement.min_start_goal_distance = 15.0;
  const Scene s = generateScene(c, 4);
  EXPECT_GE((s.goal.position() - s.start.position()).norm(), 15.0);
}
