#include <gtest/gtest.h>

#include "hybridnav/learning/envs/pendulum.hpp"
#include "hybridnav/learning/training/train_loop.hpp"

using namespace hybridnav::learning;

namespace {

/// A short Pendulum budget: 1000 random steps, then 7000 steps with one update each.
Td3Config smokeConfig() {
  Td3Config c = pendulumZooConfig();
  c.actor_hidden = {128, 128};
  c.critic_hidden = {128, 128};
  c.warmup_steps = 1000;
  c.batch_size = 128;
  c.train_freq = 1;
  c.gradient_steps = 1;
  return c;
}

}  // namespace

TEST(TrainingSmoke, Td3SwingsThePendulumUpWithinEightThousandSteps) {
  // An untrained policy scores about -1200 on Pendulum-v1; a swing-up policy about -150.
  const Td3Config config = smokeConfig();
  PendulumEnv env, eval_env;
  Td3Agent untrained(3, 1, config, 1);
  const double before = evaluatePolicy(untrained, eval_env, 10, 99).mean_return;
  EXPECT_LT(before, -600.0);
  const TrainResult result = trainTd3(env, eval_env, config, 8000, 1);
  EXPECT_GT(result.final_eval.mean_return, -400.0);
  EXPECT_EQ(result.updates, 7000);
  EXPECT_EQ(result.episode_returns.size(), 40u);
}

TEST(TrainingSmoke, SameSeedSameRun) {
  Td3Config config = smokeConfig();
  config.actor_hidden = {32};
  config.critic_hidden = {32};
  config.warmup_steps = 200;
  PendulumEnv env, eval_env;
  const TrainResult a = trainTd3(env, eval_env, config, 600, 5, 2);
  const TrainResult b = trainTd3(env, eval_env, config, 600, 5, 2);
  const TrainResult c = trainTd3(env, eval_env, config, 600, 6, 2);
  EXPECT_EQ(a.episode_returns, b.episode_returns);
  EXPECT_EQ(a.final_eval.returns, b.final_eval.returns);
  EXPECT_NE(a.final_eval.returns, c.final_eval.returns);
}

TEST(TrainingSmoke, EvaluationIsDeterministicPerSeed) {
  Td3Agent agent(3, 1, smokeConfig(), 2);
  PendulumEnv env;
  const EvalResult a = evaluatePolicy(agent, env, 3, 7);
  const EvalResult b = evaluatePolicy(agent, env, 3, 7);
  EXPECT_EQ(a.returns, b.returns);
  EXPECT_EQ(a.returns.size(), 3u);
  EXPECT_NE(a.returns[0], a.returns[1]);  // different initial states
}
