#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/envs/env_registry.hpp"
#include "hybridnav/learning/envs/nav_env.hpp"
#include "hybridnav/learning/envs/observation.hpp"
#include "hybridnav/learning/policy_controller.hpp"
#include "test_support.hpp"

using namespace hybridnav;
using learning::DamagedBeams;
using learning::NavSpec;
using learning::ObservationBuilder;

namespace {

NavSpec smallSpec(DamagedBeams damaged, int frames = 1) {
  NavSpec s;
  s.bins = 4;
  s.frames = frames;
  s.damaged = damaged;
  s.lidar_beams = 8;
  s.lidar_max_range = 10.0;
  s.range_scale = 10.0;
  return s;
}

/// An empty 8 x 8 m room with a 360-beam LiDAR; goals 2-3 m away.
std::string roomEnvYaml() {
  return R"(type: navigation
observation: {bins: 12, frames: 1, damaged: zero}
max_steps: 200
scene_pool: 2
stages:
  - goal_min_distance: 2.0
    goal_max_distance: 3.0
    scenes:
      - generator: {type: random, seed: 3, width: 8, height: 8, resolution: 0.05, boxes: 0,
                    circles: 0, min_start_goal_distance: 3}
        robot: {footprint: circle, radius: 0.2}
        lidar: {beams: 36, fov_deg: 360, min_range: 0.1, max_range: 6.0}
)";
}

/// The room with a second stage of goals 4-5 m away; five successes in a row move it on.
std::string twoStageYaml() {
  std::string yaml = roomEnvYaml();
  yaml.replace(yaml.find("stages:"), 7,
               "curriculum: {advance_success_rate: 0.8, window: 5}\nstages:");
  yaml += R"(  - goal_min_distance: 4.0
    goal_max_distance: 5.0
    scenes:
      - generator: {type: random, seed: 3, width: 8, height: 8, resolution: 0.05, boxes: 0,
                    circles: 0, min_start_goal_distance: 3}
        robot: {footprint: circle, radius: 0.2}
        lidar: {beams: 36, fov_deg: 360, min_range: 0.1, max_range: 6.0}
)";
  return yaml;
}

}  // namespace

TEST(ObservationBuilder, BinsAreTheNormalisedMinimumPerBin) {
  ObservationBuilder b(smallSpec(DamagedBeams::Zero));
  const std::vector<float> scan = {1, 2, 3, 4, 5, 6, 10, 9};
  const Eigen::VectorXf bins = b.bins(scan);
  ASSERT_EQ(bins.size(), 4);
  EXPECT_FLOAT_EQ(bins[0], 0.1f);
  EXPECT_FLOAT_EQ(bins[1], 0.3f);
  EXPECT_FLOAT_EQ(bins[2], 0.5f);
  EXPECT_FLOAT_EQ(bins[3], 0.9f);
}

TEST(ObservationBuilder, DeadBeamsPassThroughOrAreMasked) {
  const std::vector<float> scan = {0, 2, 3, 4, 0, 0, 10, 9};
  const Eigen::VectorXf zero = ObservationBuilder(smallSpec(DamagedBeams::Zero)).bins(scan);
  EXPECT_FLOAT_EQ(zero[0], 0.0f);  // a dead beam reads as 0
  EXPECT_FLOAT_EQ(zero[2], 0.0f);
  const Eigen::VectorXf mask = ObservationBuilder(smallSpec(DamagedBeams::Mask)).bins(scan);
  ASSERT_EQ(mask.size(), 8);
  EXPECT_FLOAT_EQ(mask[0], 0.2f);      // minimum over the live beam
  EXPECT_FLOAT_EQ(mask[2], 1.0f);      // no live beam: max range
  EXPECT_FLOAT_EQ(mask[4 + 0], 0.5f);  // validity: 1 of 2 beams live
  EXPECT_FLOAT_EQ(mask[4 + 2], 0.0f);
  EXPECT_FLOAT_EQ(mask[4 + 3], 1.0f);
}

TEST(ObservationBuilder, GoalInPolarFormAndFrameStack) {
  NavSpec spec = smallSpec(DamagedBeams::Zero, 2);
  ObservationBuilder b(spec);
  const std::vector<float> far(8, 10.0f), near(8, 1.0f);
  const world::Pose2D robot{1.0, 1.0, world::kPi / 2};
  // A waypoint 2 m to the robot's left (world -x when facing +y).
  Eigen::VectorXf o = b.build(far, robot, {-1.0, 1.0, 0.0}, {-1.0, 1.0, 0.0}, {0.5f, -0.5f});
  ASSERT_EQ(o.size(), spec.observationDim());
  ASSERT_EQ(o.size(), 2 * 4 + 3 + 2);
  EXPECT_FLOAT_EQ(o[8], 2.0f / 5.0f);
  EXPECT_NEAR(o[9], 0.0f, 1e-6);
  EXPECT_NEAR(o[10], 1.0f, 1e-6);
  EXPECT_FLOAT_EQ(o[11], 0.5f);
  EXPECT_FLOAT_EQ(o[0], 1.0f);  // first build fills both frames
  EXPECT_FLOAT_EQ(o[4], 1.0f);
  o = b.build(near, robot, {-1.0, 1.0, 0.0}, {-1.0, 1.0, 0.0}, {0.5f, -0.5f});
  EXPECT_FLOAT_EQ(o[0], 1.0f);  // older frame first
  EXPECT_FLOAT_EQ(o[4], 0.1f);
}

TEST(NavSpec, JsonRoundTripAndSensorCheck) {
  NavSpec s = smallSpec(DamagedBeams::Mask, 3);
  s.next_waypoint = true;
  s.v_max = 0.7;
  const NavSpec back = NavSpec::fromJson(s.toJson());
  EXPECT_EQ(back.toJson(), s.toJson());
  world::LidarSpec lidar;
  lidar.beams = 8;
  lidar.max_range = 10.0;
  EXPECT_NO_THROW(s.requireSensor(lidar));
  lidar.beams = 360;
  try {
    s.requireSensor(lidar);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lidar.beams"), std::string::npos) << e.what();
  }
  EXPECT_THROW(NavSpec::fromJson("{\"bins\": 3}"), core::InputError);
}

TEST(NavEnv, ResetIsSeededAndDrivingAtTheGoalSucceeds) {
  auto env = learning::makeEnvironment(roomEnvYaml(), test::sourcePath("data/configs"));
  learning::Environment& e = *env.train;
  const Eigen::VectorXf a = e.reset(5), b = e.reset(5), c = e.reset(6);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  // A proportional steering law toward the goal in the empty room reaches it.
  int successes = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    Eigen::VectorXf obs = e.reset(seed);
    const int goal = 12;  // goal block after the 12 scan bins
    double total = 0.0;
    for (int k = 0; k < 200; ++k) {
      const float bearing = std::atan2(obs[goal + 2], obs[goal + 1]);
      Eigen::Vector2f action(std::abs(bearing) < 0.5f ? 1.0f : -1.0f,
                             std::clamp(2.0f * bearing, -1.0f, 1.0f));
      const learning::StepResult r = e.step(action);
      total += r.reward;
      obs = r.obs;
      if (r.terminated || r.truncated) {
        successes += r.success;
        EXPECT_FALSE(r.collision);
        if (r.success) {
          EXPECT_GT(total, 10.0);  // success bonus plus progress
        }
        break;
      }
    }
  }
  EXPECT_EQ(successes, 10);
}

TEST(NavEnv, PathFractionTracksWaypointsInTrainingAndLocalGoalsInEvaluation) {
  const double scale = NavSpec{}.goal_scale;
  auto waypointAndGoal = [&](learning::Environment& e, std::uint64_t seed) {
    const Eigen::VectorXf obs = e.reset(seed);
    const auto& nav = dynamic_cast<learning::NavEnv&>(e);
    return std::pair{obs[12] * scale,
                     world::distance(nav.pose().position(), nav.goal().position())};
  };
  auto paths = learning::makeEnvironment(
      roomEnvYaml() + "goals: {path_fraction: 1.0, spacing: 0.5}\n", test::sourcePath("."));
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const auto [waypoint, goal] = waypointAndGoal(*paths.train, seed);
    EXPECT_LE(waypoint, 0.5 + 1e-4);  // the first waypoint of the straight path
    EXPECT_GE(goal, 2.0 - 0.05);
    const auto [eval_waypoint, eval_goal] = waypointAndGoal(*paths.eval, seed);
    EXPECT_NEAR(eval_waypoint, eval_goal, 1e-4);  // held out: the goal itself
  }
  EXPECT_THROW(learning::makeEnvironment(roomEnvYaml() + "goals: {path_fraction: 1.5}\n", "."),
               core::InputError);
}

TEST(NavEnv, MemoryFillHandsThePolicyNoDeadBeams) {
  const std::string damaged = learning::withCorruption(
      std::string(roomEnvYaml()).replace(roomEnvYaml().find("damaged: zero"), 13, "damaged: mask"),
      "sectors:fraction=25%,k=2");
  auto validity = [](learning::Environment& e) -> Eigen::VectorXf {
    Eigen::VectorXf obs = e.reset(3);
    for (int k = 0; k < 20; ++k) obs = e.step(Eigen::Vector2f(0.0f, 1.0f)).obs;  // turn
    return obs.segment(12, 12);  // the validity channel of the 12 bins
  };
  auto raw = learning::makeEnvironment(damaged, ".");
  EXPECT_LT(validity(*raw.train).minCoeff(), 1.0f);  // dead sectors show
  auto filled = learning::makeEnvironment(learning::withDeadBeamFill(damaged, "memory"), ".");
  EXPECT_EQ(validity(*filled.train).minCoeff(), 1.0f);
  EXPECT_THROW(learning::withDeadBeamFill(damaged, "magic"), core::InputError);
}

TEST(NavEnv, CollisionEndsTheEpisodeWithThePenalty) {
  auto env = learning::makeEnvironment(roomEnvYaml(), test::sourcePath("data/configs"));
  learning::Environment& e = *env.train;
  e.reset(1);
  // Full speed straight ahead, never turning, must hit a wall of the 8 m room.
  learning::StepResult r;
  for (int k = 0; k < 200; ++k) {
    r = e.step(Eigen::Vector2f(1.0f, 0.0f));
    if (r.terminated || r.truncated) break;
  }
  if (!r.success) {
    EXPECT_TRUE(r.collision);
    EXPECT_TRUE(r.terminated);
    EXPECT_LT(r.reward, -5.0);
  }
}

TEST(NavEnv, BadConfigNamesTheField) {
  try {
    learning::makeEnvironment("type: navigation\nobservation: {binz: 3}\nstages: []\n", ".");
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("binz"), std::string::npos) << e.what();
  }
  EXPECT_THROW(learning::makeEnvironment("type: navigation\nstages: []\n", "."), core::InputError);
  EXPECT_THROW(learning::makeEnvironment("type: teleport\n", "."), core::InputError);
}

TEST(PolicyController, RejectsAnActorOfTheWrongSize) {
  core::Rng rng(1);
  NavSpec spec = smallSpec(DamagedBeams::Zero);
  nn::Mlp wrong(spec.observationDim() + 1, nn::mlpLayers({8}, 2, nn::Relu{}, nn::Tanh{}), rng);
  EXPECT_THROW(learning::PolicyController(wrong, spec), core::InputError);
}

TEST(NavEnv, CurriculumAdvancesOnTheRunningSuccessRate) {
  // Stage 0: goals 2-3 m; stage 1: goals 4-5 m. Five successes in a row move it on.
  const std::string yaml = twoStageYaml();
  auto env = learning::makeEnvironment(yaml, test::sourcePath("data/configs"));
  auto& nav = dynamic_cast<learning::NavEnv&>(*env.train);
  EXPECT_EQ(dynamic_cast<learning::NavEnv&>(*env.eval).stage(), 1);  // evaluation: the last stage
  int episodes = 0;
  while (nav.stage() == 0 && episodes < 20) {
    Eigen::VectorXf obs = nav.reset(100 + episodes++);
    const double d = world::distance(nav.pose().position(), nav.goal().position());
    EXPECT_GE(d, 2.0 - 0.05);
    EXPECT_LE(d, 3.0 + 0.05);
    for (int k = 0; k < 200; ++k) {
      const float bearing = std::atan2(obs[14], obs[13]);
      const learning::StepResult r = nav.step(Eigen::Vector2f(
          std::abs(bearing) < 0.5f ? 1.0f : -1.0f, std::clamp(2.0f * bearing, -1.0f, 1.0f)));
      obs = r.obs;
      if (r.terminated || r.truncated) break;
    }
  }
  EXPECT_EQ(nav.stage(), 1);
  EXPECT_EQ(episodes, 5);
  nav.reset(999);
  const double d = world::distance(nav.pose().position(), nav.goal().position());
  EXPECT_GE(d, 4.0 - 0.05);
}

TEST(NavEnv, CurriculumStateRoundTripsForExactResume) {
  auto a = learning::makeEnvironment(twoStageYaml(), test::sourcePath("data/configs"));
  auto b = learning::makeEnvironment(twoStageYaml(), test::sourcePath("data/configs"));
  auto& nav = dynamic_cast<learning::NavEnv&>(*a.train);
  EXPECT_EQ(nav.persistentState(), "0:");
  nav.restorePersistentState("1:01");
  EXPECT_EQ(nav.stage(), 1);
  EXPECT_EQ(nav.persistentState(), "1:01");
  b.train->restorePersistentState(nav.persistentState());
  EXPECT_EQ(nav.reset(7), b.train->reset(7));  // the same episode of the same stage
  EXPECT_GE(world::distance(nav.pose().position(), nav.goal().position()), 4.0 - 0.05);
  nav.restorePersistentState("");  // checkpoints without a curriculum state: the start
  EXPECT_EQ(nav.stage(), 0);
  for (const char* bad : {"2:", "x:1", "0:012", "0:111111", "1"})
    EXPECT_THROW(nav.restorePersistentState(bad), core::InputError) << bad;
}

TEST(NavEnv, BarnWorldsAsTrainingScenes) {
  const auto barn = test::sharedData("barn");
  if (!std::filesystem::exists(barn)) GTEST_SKIP() << "no shared data at " << barn;
  const std::string yaml = R"(type: navigation
observation: {bins: 20, frames: 1, damaged: mask}
stages:
  - goal_min_distance: 1.0
    goal_max_distance: 3.0
    scenes:
      - barn: )" + barn.string() +
                           R"(
        worlds: 1-3,7
)";
  auto env = learning::makeEnvironment(yaml, ".");
  const auto& nav = dynamic_cast<learning::NavEnv&>(*env.train);
  ASSERT_EQ(nav.config().stages.front().scenes.size(), 4u);
  EXPECT_EQ(nav.config().stages.front().scenes[3].scene.name, "barn_7");
  env.train->reset(1);
  EXPECT_THROW(
      learning::makeEnvironment(std::string(yaml).replace(yaml.find("1-3,7"), 5, "299-300"), "."),
      core::InputError);
}
