// Sizes, counts and iteration numbers of training configs are bounded before anything is
// allocated (learning/limits.hpp), and their messages stay on one line.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "hybridnav/core/error.hpp"
#include "hybridnav/core/random.hpp"
#include "hybridnav/learning/algorithms/budget.hpp"
#include "hybridnav/learning/algorithms/td3_bench.hpp"
#include "hybridnav/learning/buffers/replay_buffer.hpp"
#include "hybridnav/learning/envs/env_registry.hpp"
#include "hybridnav/learning/envs/nav_env.hpp"
#include "hybridnav/learning/limits.hpp"
#include "hybridnav/learning/training/train_config.hpp"
#include "hybridnav/nn/network.hpp"

using namespace hybridnav::learning;
namespace nn = hybridnav::nn;
using hybridnav::core::InputError;

namespace {

/// The InputError message of parsing a training config ("" when it parses).
std::string configError(const std::string& yaml) {
  try {
    parseTrainingConfig(yaml, "cfg.yaml", "/configs");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void expectMessage(const std::string& message, std::initializer_list<std::string> parts) {
  ASSERT_FALSE(message.empty()) << "no error";
  for (const char c : message) EXPECT_FALSE(static_cast<unsigned char>(c) < 0x20) << message;
  for (const std::string& p : parts)
    EXPECT_NE(message.find(p), std::string::npos) << "'" << message << "' lacks '" << p << "'";
}

/// A navigation env block with these observation settings (no scene is read to size it).
std::string navEnv(const std::string& observation, const std::string& extra = "") {
  return "env:\n  type: navigation\n  observation: " + observation + "\n" + extra +
         "  stages: [{goal_min_distance: 1, goal_max_distance: 2, scenes: []}]\n";
}

}  // namespace

TEST(TrainingBudget, LayerWidthsParametersAndReplayAreBoundedWhenParsed) {
  const std::string pendulum = "env: {type: pendulum}\n";
  expectMessage(configError("td3: {actor_hidden: [1048576, 300]}\n" + pendulum),
                {"cfg.yaml", "td3.actor_hidden[0]", std::to_string(nn::kMaxLayerWidth)});
  expectMessage(configError("td3: {critic_hidden: [100000, 100000]}\n" + pendulum),
                {"td3.critic_hidden[0]", std::to_string(nn::kMaxLayerWidth)});
  // Every width allowed, the product not: 16384^2 weights per critic.
  expectMessage(configError("td3: {actor_hidden: [16384, 16384]}\n" + pendulum),
                {"parameters", std::to_string(nn::kMaxNetworkParameters)});
  // 10^9 transitions of 3 + 3 + 1 + 1 floats: 32 GB.
  expectMessage(configError("td3: {buffer_size: 1000000000}\n" + pendulum),
                {"td3.buffer_size", "GiB"});
  expectMessage(configError("td3: {num_critics: 1000}\n" + pendulum),
                {"td3.num_critics", std::to_string(kMaxCritics)});
  expectMessage(configError("td3: {batch_size: 1000000}\n" + pendulum),
                {"td3.batch_size", std::to_string(kMaxBatchSize)});
  expectMessage(configError("td3: {gradient_steps: 1000000000}\n" + pendulum),
                {"td3.gradient_steps"});
  expectMessage(configError("trainer: {steps: 100000000000}\n" + pendulum),
                {"trainer.steps", std::to_string(kMaxTrainSteps)});
  expectMessage(configError("trainer: {eval_episodes: 2000000000}\n" + pendulum),
                {"trainer.eval_episodes"});
  // The shipped sizes pass.
  EXPECT_EQ(configError("td3: {actor_hidden: [400, 300], buffer_size: 1000000}\n" + pendulum), "");
}

TEST(TrainingBudget, NavigationObservationSizesTheNetworksBeforeAnySceneIsRead) {
  // frames: 10^6 would make every observation 10^6 scans long.
  expectMessage(configError(navEnv("{bins: 20, frames: 1000000}")),
                {"env.observation.frames", std::to_string(kMaxFrames)});
  expectMessage(configError(navEnv("{bins: 1000000000}")), {"env.observation.bins"});
  // 1024 bins x 64 frames x 2 (mask) = 131075 rows: beyond the observation limit.
  expectMessage(configError(navEnv("{bins: 1024, frames: 64, damaged: mask}")),
                {"observation dimension", std::to_string(kMaxObservationDim)});
  // The replay budget counts the real observation: 360 bins x 8 frames, 10^7 transitions.
  expectMessage(configError("td3: {buffer_size: 10000000}\n" + navEnv("{bins: 360, frames: 8}")),
                {"td3.buffer_size"});
  const EnvironmentDims dims = environmentDims("type: navigation\nobservation: {bins: 20}\n");
  NavSpec spec;
  spec.bins = 20;
  EXPECT_EQ(dims.observation, spec.observationDim());
  EXPECT_EQ(dims.action, 2);
}

TEST(TrainingBudget, EnvCountsAreBoundedBeforeThePoolIsBuilt) {
  const std::string scene = R"(
  - goal_min_distance: 2.0
    goal_max_distance: 3.0
    scenes:
      - generator: {type: random, seed: 3, width: 8, height: 8, boxes: 0, circles: 0,
                    min_start_goal_distance: 3}
        lidar: {beams: 36}
)";
  const auto error = [&](const std::string& extra) {
    try {
      parseNavEnvConfig("type: navigation\nobservation: {bins: 12}\n" + extra + "stages:" + scene,
                        ".");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  expectMessage(error("scene_pool: 1000000000\n"),
                {"env.scene_pool", std::to_string(kMaxScenePool)});
  expectMessage(error("max_steps: 2000000000\n"), {"env.max_steps"});
  expectMessage(error("curriculum: {window: 1000000000}\n"), {"env.curriculum.window"});
  EXPECT_EQ(error("scene_pool: 2\n"), "");
}

TEST(TrainingBudget, EchoedConfigValuesStayOnOneLine) {
  expectMessage(configError("td3: {gamma: \"0.9\\nx\"}\nenv: {type: pendulum}\n"),
                {"td3.gamma", "\\n"});
  expectMessage(configError("\"td\\n3\": {}\nenv: {type: pendulum}\n"), {"\\n"});
  expectMessage(configError("env: {type: \"pend\\nulum\"}\n"), {"env.type", "\\n"});
}

TEST(TrainingBudget, ParameterCountMatchesTheBuiltNetwork) {
  hybridnav::core::Rng rng(1);
  std::vector<nn::Layer> layers = nn::convEncoderLayers({2, 36, {{8, 5, 2}, {4, 3, 1}}}, 5);
  for (const nn::Layer& l : nn::mlpLayers({64, 32}, 2, nn::Relu{}, nn::Tanh{})) layers.push_back(l);
  const nn::Mlp net(2 * 36 + 5, layers, rng);
  EXPECT_EQ(networkParameters(2 * 36 + 5, layers), static_cast<std::int64_t>(net.numParams()));
  const std::vector<nn::Layer> mlp = nn::mlpLayers({400, 300}, 1);
  EXPECT_EQ(networkParameters(26, mlp), 26 * 400 + 400 + 400 * 300 + 300 + 300 + 1);
}

TEST(TrainingBudget, BenchAndReplayBufferCheckBeforeAllocating) {
  EXPECT_THROW(td3Bench(24, {16384, 16384}, 256, 0.01), InputError);
  EXPECT_THROW(td3Bench(24, {100000, 100000}, 256, 0.01), InputError);
  EXPECT_THROW(ReplayBuffer(24, 2, 1'000'000'000), InputError);
}
