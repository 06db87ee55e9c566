// The composition layer: MethodSpec validation, the controller registry, and runs.
#include <gtest/gtest.h>

#include <algorithm>

#include "hybridnav/compose/navigation_method.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/planning/planner_registry.hpp"
#include "hybridnav/planning/safety_filter.hpp"
#include "hybridnav/world/scene_io.hpp"
#include "test_support.hpp"

using namespace hybridnav;
using compose::MethodSpec;

namespace {

/// An open 8 x 8 m room, start and goal 5 m apart.
world::Scene room() {
  world::Scene s;
  s.name = "room";
  s.grid = test::walledGrid(160, 160, 0.05);
  s.start = {1.5, 4.0, 0.0};
  s.goal = {6.5, 4.0, 0.0};
  s.time_limit = 60.0;
  return s;
}

/// A controller from outside the library: drives straight at 0.4 m/s.
class Straight final : public planning::LocalController {
 public:
  world::Twist command(const planning::Observation& o) override {
    const world::Vec2 local = o.pose.inverseTransform(o.waypoint.position());
    return {0.4, std::clamp(2.0 * std::atan2(local.y, local.x), -1.0, 1.0)};
  }
  std::string name() const override { return "straight"; }
};

}  // namespace

TEST(MethodSpec, ValidateNamesTheBadField) {
  MethodSpec m;
  m.controller = "teleport";
  try {
    m.validate();
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("controller: unknown 'teleport'"), std::string::npos);
  }
  m.controller = "dwa";
  m.robot = "husky";
  EXPECT_THROW(m.validate(), core::InputError);
  m.robot = "jackal";
  m.corruption = "sectors:k=banana";
  EXPECT_THROW(m.validate(), core::InputError);
  m.corruption = "";
  m.margin = -1.0;
  EXPECT_THROW(m.validate(), core::InputError);
  m.margin = 0.1;
  EXPECT_NO_THROW(m.validate());
}

TEST(ControllerRegistry, AnOutsideControllerRunsLikeABuiltInOne) {
  compose::registerController("straight", [](const world::Scene&, const MethodSpec&) {
    return compose::ControllerChoice{std::make_unique<Straight>(), {0.5, 0.4}, true};
  });
  const auto names = compose::controllerNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "straight"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "dwa"), names.end());
  MethodSpec m;
  m.controller = "straight";
  const std::vector<compose::RunRow> rows = compose::runNavigation({{room(), 1}}, m);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_TRUE(rows[0].score.success);
  EXPECT_NEAR(rows[0].score.distance, 5.0, 0.5);
}

TEST(ControllerRegistry, TheSafetyFilterAndTheRobotProfileComeFromTheSpec) {
  MethodSpec m;
  m.controller = "dwa";
  m.safety_filter = true;
  m.robot = "jackal";
  const world::Scene scene = compose::prepareScene(room(), m);
  EXPECT_EQ(scene.robot.footprint.kind, world::Footprint::Kind::Rectangle);
  EXPECT_EQ(scene.lidar.beams, 720);
  compose::ControllerChoice c = compose::makeController(m, scene);
  EXPECT_EQ(c.controller->name(), "dwa+safety");
  EXPECT_NE(dynamic_cast<planning::SafetyFilter*>(c.controller.get()), nullptr);
  const std::vector<compose::RunRow> rows = compose::runNavigation({{room(), 3}}, m);
  EXPECT_TRUE(rows.at(0).score.success);
}

TEST(ControllerRegistry, TheJackalProfileDefaultsToTheJackalPolicy) {
  // The shipped policies' paths are relative to the repository.
  const std::filesystem::path here = std::filesystem::current_path();
  std::filesystem::current_path(HYBRIDNAV_SOURCE_DIR);
  MethodSpec m;
  m.controller = "policy";
  m.robot = "jackal";
  const world::Scene jackal = compose::prepareScene(room(), m);
  // td3_jackal reads the Jackal's 720-beam LiDAR and tracks waypoints 1 m apart.
  EXPECT_EQ(compose::makeController(m, jackal).waypoints.spacing, 1.0);
  EXPECT_TRUE(compose::runNavigation({{room(), 3}}, m).at(0).score.success);
  // The disc's default (td3_clean, 360 beams) does not fit the Jackal's sensor.
  m.policy = compose::kShippedPolicy;
  EXPECT_THROW(compose::makeController(m, jackal), core::InputError);
  std::filesystem::current_path(here);
}

TEST(RunNavigation, TwoThreadsGiveTheRowsOfOne) {
  // Four rooms with a pillar between start and goal, OMPL planning (its queries serialised by
  // the registry) and DWA: the rows in scene order, equal to the serial ones.
  std::vector<compose::NavigationScene> scenes;
  for (int k = 0; k < 4; ++k) {
    world::Scene s = room();
    s.name = "room" + std::to_string(k);
    auto grid = test::walledGrid(160, 160, 0.05);
    for (int i = 75; i < 85; ++i)
      for (int j = 70 + 3 * k; j < 90 + 3 * k; ++j) grid->set(i, j, world::CellState::Occupied);
    s.grid = grid;
    s.goal = {6.5, 3.0 + 0.5 * k, 0.0};
    scenes.push_back({s, static_cast<std::uint64_t>(10 + k)});
  }
  MethodSpec m;
  m.planner = "RRTConnect";
  m.controller = "dwa";
  const auto one = compose::runNavigation(scenes, m);
  const auto two = compose::runNavigation(scenes, m, {}, 2);
  ASSERT_EQ(one.size(), 4u);
  ASSERT_EQ(two.size(), 4u);
  for (std::size_t k = 0; k < one.size(); ++k) {
    EXPECT_EQ(two[k].run, static_cast<int>(k));
    EXPECT_EQ(two[k].scene, one[k].scene);
    EXPECT_EQ(two[k].score.distance, one[k].score.distance) << k;  // bit for bit
    EXPECT_EQ(two[k].score.time, one[k].score.time) << k;
    EXPECT_EQ(two[k].score.collisions, one[k].score.collisions) << k;
    EXPECT_EQ(two[k].score.success, one[k].score.success) << k;
    EXPECT_EQ(two[k].replans, one[k].replans) << k;
    EXPECT_TRUE(one[k].score.goal_reached) << k;
  }
  EXPECT_THROW(compose::runNavigation(scenes, m, {}, 0), core::InputError);
}

TEST(RunNavigation, TheDefaultPlannerGivesTheSameRunsOnAQuietAndABusyMachine) {
  // office_01 as `hybridnav navigate --scene` runs it: the default planner (OMPL guided by A*,
  // bounded by work, not by the clock) and the shipped policy; then again with both cores busy.
  // Under the sanitizers a query of the work budget takes several times the navigator's 1 s cap
  // with both cores busy, so the cap (reported, not silent) would decide: Release checks this.
  if (test::kTimeScale > 1.0) GTEST_SKIP() << "the navigator's 1 s planning cap binds under ASan";
  const std::filesystem::path here = std::filesystem::current_path();
  std::filesystem::current_path(HYBRIDNAV_SOURCE_DIR);
  const world::LoadedScene office = world::loadSceneFile("data/scenes/office_01.yaml");
  MethodSpec m;
  m.planner = planning::kDefaultPlanner;
  const std::vector<compose::NavigationScene> scenes = {{office.scene, 1}};
  const auto quiet = compose::runNavigation(scenes, m);
  std::vector<compose::RunRow> busy;
  {
    const test::BusyLoad load(2);
    busy = compose::runNavigation(scenes, m);
  }
  std::filesystem::current_path(here);
  ASSERT_EQ(quiet.size(), 1u);
  ASSERT_EQ(busy.size(), 1u);
  EXPECT_TRUE(quiet[0].score.goal_reached);
  EXPECT_EQ(busy[0].score.distance, quiet[0].score.distance);  // bit for bit
  EXPECT_EQ(busy[0].score.time, quiet[0].score.time);
  EXPECT_EQ(busy[0].score.min_clearance, quiet[0].score.min_clearance);
  EXPECT_EQ(busy[0].score.spl, quiet[0].score.spl);
  EXPECT_EQ(busy[0].replans, quiet[0].replans);
}

TEST(ControllerRegistry, NamesSayWhichPolicyRunsAndRefuseTheOtherAlgorithm) {
  const std::filesystem::path here = std::filesystem::current_path();
  std::filesystem::current_path(HYBRIDNAV_SOURCE_DIR);
  MethodSpec m;
  m.robot = "jackal";
  m.controller = "td3";  // the Jackal's TD3 policy
  auto p = compose::policyProvenance(m);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->file.filename(), "td3_jackal.safetensors");
  EXPECT_EQ(p->algorithm, "td3");
  EXPECT_EQ(p->sha256.size(), 64u);
  m.controller = "policy";  // the Jackal's policy of record: TD3 too
  EXPECT_EQ(compose::policyProvenance(m)->file.filename(), "td3_jackal.safetensors");
  m.controller = "ppo";
  EXPECT_EQ(compose::policyProvenance(m)->file.filename(), "ppo_jackal_conv.safetensors");
  EXPECT_EQ(compose::policyProvenance(m)->algorithm, "ppo");
  // td3 given a PPO file: refused, naming the file and what trained it.
  m.controller = "td3";
  m.policy = compose::kShippedJackalPpoPolicy;
  const world::Scene jackal = compose::prepareScene(room(), m);
  try {
    compose::makeController(m, jackal);
    ADD_FAILURE() << "a PPO file ran under the td3 name";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("was trained with ppo"), std::string::npos) << e.what();
  }
  // No PPO policy is shipped for the disc robot.
  MethodSpec disc;
  disc.controller = "ppo";
  EXPECT_THROW(compose::policyProvenance(disc), core::InputError);
  disc.controller = "dwa";
  EXPECT_FALSE(compose::policyProvenance(disc));
  std::filesystem::current_path(here);
}
