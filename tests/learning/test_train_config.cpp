#include <gtest/gtest.h>

#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/envs/pendulum.hpp"
#include "hybridnav/learning/training/train_config.hpp"
#include "hybridnav/learning/training/train_loop.hpp"
#include "hybridnav/nn/json.hpp"

using namespace hybridnav::learning;
namespace nn = hybridnav::nn;
using hybridnav::core::InputError;

namespace {

TrainingConfig parse(const std::string& yaml) {
  return parseTrainingConfig(yaml, "cfg.yaml", "/configs");
}

std::string parseError(const std::string& yaml) {
  try {
    parse(yaml);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(TrainConfig, ReadsEveryField) {
  const TrainingConfig c = parse(R"(
description: all fields
td3:
  actor_hidden: [64, 32]
  critic_hidden: [128]
  encoder:
    channels: 2
    bins: 36
    stages: [{out_channels: 8, kernel: 5, stride: 2}, {out_channels: 4, kernel: 3, stride: 1}]
    activation: leaky_relu
  num_critics: 1
  gamma: 0.95
  tau: 0.01
  actor_lr: 3.0e-4
  critic_lr: 1e-3
  adam_beta1: 0.8
  adam_beta2: 0.99
  adam_eps: 1e-6
  batch_size: 64
  policy_delay: 1
  target_noise: 0
  target_noise_clip: 0.25
  exploration_noise: 0.3
  exploration_noise_final: 0.05
  exploration_decay_steps: 5000
  buffer_size: 12345
  warmup_steps: 100
  train_freq: 4
  gradient_steps: 2
trainer:
  steps: 777
  eval_every: 100
  eval_episodes: 3
  eval_seed: 2000000000
  checkpoint_every: 50
  checkpoint: out/run.ckpt
  log: /tmp/log.csv
  log_every: 10
  stats_window: 7
  actor_freeze_updates: 9
  seed: 18446744073709551615
env:
  type: pendulum
)");
  const Td3Config& t = c.td3;
  EXPECT_EQ(t.actor_hidden, (std::vector<int>{64, 32}));
  EXPECT_EQ(t.critic_hidden, (std::vector<int>{128}));
  ASSERT_TRUE(t.encoder.has_value());
  EXPECT_EQ(t.encoder->channels, 2);
  EXPECT_EQ(t.encoder->bins, 36);
  ASSERT_EQ(t.encoder->stages.size(), 2u);
  EXPECT_EQ(t.encoder->stages[1].out_channels, 4);
  EXPECT_EQ(t.encoder->stages[1].kernel, 3);
  EXPECT_EQ(t.encoder->stages[1].stride, 1);
  EXPECT_EQ(t.encoder->activation, nn::Activation::LeakyRelu);
  EXPECT_EQ(t.num_critics, 1);
  EXPECT_EQ(t.gamma, 0.95f);
  EXPECT_EQ(t.tau, 0.01f);
  EXPECT_EQ(t.actor_lr, 3e-4);
  EXPECT_EQ(t.critic_lr, 1e-3);
  EXPECT_EQ(t.adam_beta1, 0.8);
  EXPECT_EQ(t.adam_beta2, 0.99);
  EXPECT_EQ(t.adam_eps, 1e-6);
  EXPECT_EQ(t.batch_size, 64);
  EXPECT_EQ(t.policy_delay, 1);
  EXPECT_EQ(t.target_noise, 0.0f);
  EXPECT_EQ(t.target_noise_clip, 0.25f);
  EXPECT_EQ(t.exploration_noise, 0.3f);
  EXPECT_EQ(t.exploration_noise_final, 0.05f);
  EXPECT_EQ(t.exploration_decay_steps, 5000);
  EXPECT_EQ(t.buffer_size, 12345);
  EXPECT_EQ(t.warmup_steps, 100);
  EXPECT_EQ(t.train_freq, 4);
  EXPECT_EQ(t.gradient_steps, 2);
  const TrainerConfig& r = c.trainer;
  EXPECT_EQ(r.steps, 777);
  EXPECT_EQ(r.eval_every, 100);
  EXPECT_EQ(r.eval_episodes, 3);
  EXPECT_EQ(r.eval_seed, 2'000'000'000u);
  EXPECT_EQ(r.checkpoint_every, 50);
  EXPECT_EQ(r.checkpoint, std::filesystem::path("/configs/out/run.ckpt"));  // relative: config dir
  EXPECT_EQ(r.log, std::filesystem::path("/tmp/log.csv"));                  // absolute: kept
  EXPECT_EQ(r.log_every, 10);
  EXPECT_EQ(r.stats_window, 7);
  EXPECT_EQ(r.actor_freeze_updates, 9);
  EXPECT_EQ(r.seed, 18446744073709551615ull);
  EXPECT_EQ(c.base_dir, std::filesystem::path("/configs"));
  EXPECT_EQ(c.source, "cfg.yaml");
  EXPECT_NE(c.env_yaml.find("pendulum"), std::string::npos);
  const EnvironmentHandle env = makeEnvironment(c.env_yaml, c.base_dir);
  EXPECT_EQ(env.train->observationDim(), 3);
}

TEST(TrainConfig, MissingFieldsKeepTheirDefaults) {
  const TrainingConfig c = parse("env: {type: pendulum}\n");
  const Td3Config d;
  EXPECT_EQ(td3ConfigJson(c.td3), td3ConfigJson(d));
  EXPECT_EQ(c.trainer.steps, TrainerConfig{}.steps);
  EXPECT_EQ(c.trainer.eval_seed, kFirstHeldOutSeed);
}

TEST(TrainConfig, BadInputNamesTheFileAndKey) {
  const auto has = [](const std::string& error, const std::string& part) {
    EXPECT_NE(error.find(part), std::string::npos) << "got: " << error << "\nwant: " << part;
  };
  has(parseError("td3: {gama: 0.9}\nenv: {type: pendulum}\n"), "cfg.yaml: unknown key 'td3.gama'");
  has(parseError("td3: {gama: 0.9}\nenv: {type: pendulum}\n"), "valid: actor_hidden, ");
  has(parseError("trainer: {step: 5}\nenv: {type: pendulum}\n"),
      "cfg.yaml: unknown key 'trainer.step'");
  has(parseError("tdd3: {}\nenv: {type: pendulum}\n"), "cfg.yaml: unknown key 'tdd3'");
  has(parseError("td3: {encoder: {bins: 8, kernal: 3}}\nenv: {type: pendulum}\n"),
      "unknown key 'td3.encoder.kernal'");
  has(parseError("td3: {encoder: {bins: 8, stages: [{kernel: 3, strde: 1}]}}\nenv: {type: x}\n"),
      "unknown key 'td3.encoder.stages[0].strde'");
  has(parseError("td3: {gamma: abc}\nenv: {type: pendulum}\n"),
      "cfg.yaml: field 'td3.gamma' must be a finite decimal number, got 'abc'");
  has(parseError("td3: {batch_size: 1.5}\nenv: {type: pendulum}\n"),
      "field 'td3.batch_size' must be an integer, got '1.5'");
  has(parseError("td3: {actor_hidden: 400}\nenv: {type: pendulum}\n"),
      "field 'td3.actor_hidden' must be a list");
  has(parseError("trainer: {seed: -1}\nenv: {type: pendulum}\n"),
      "field 'trainer.seed' must be a non-negative integer");
  has(parseError("td3: {gamma: 1.5}\nenv: {type: pendulum}\n"),
      "cfg.yaml: td3.gamma must be in [0, 1]");
  has(parseError("trainer: {eval_seed: 5}\nenv: {type: pendulum}\n"),
      "cfg.yaml: trainer.eval_seed must be >= 1000000000");
  has(parseError("td3: {}\n"), "cfg.yaml: missing the 'env' block");
  has(parseError("env: [1, 2]\n"), "'env' must be a mapping with a 'type'");
  has(parseError("td3: {gamma: 0.9\nenv: {type: pendulum}\n"), "cfg.yaml: malformed YAML");
  has(parseError("- 1\n- 2\n"), "must be a YAML mapping");
}

TEST(TrainConfig, TheShippedPendulumConfigIsTheBuiltInOne) {
  const TrainingConfig file =
      loadTrainingConfig(std::string(HYBRIDNAV_SOURCE_DIR) + "/data/configs/pendulum_td3.yaml");
  const TrainingConfig builtin = pendulumTrainingConfig();
  EXPECT_EQ(td3ConfigJson(file.td3), td3ConfigJson(builtin.td3));
  EXPECT_EQ(td3ConfigJson(file.td3), td3ConfigJson(pendulumZooConfig()));
  EXPECT_EQ(file.trainer.steps, 20'000);
  EXPECT_EQ(file.trainer.eval_episodes, builtin.trainer.eval_episodes);
  EXPECT_EQ(file.trainer.eval_every, builtin.trainer.eval_every);
  EXPECT_EQ(file.trainer.seed, builtin.trainer.seed);
  EXPECT_EQ(file.trainer.log_every, builtin.trainer.log_every);
  // RL Zoo's Pendulum-v1 TD3 settings, independently of pendulumZooConfig().
  EXPECT_EQ(file.td3.gamma, 0.98f);
  EXPECT_EQ(file.td3.buffer_size, 200'000);
  EXPECT_EQ(file.td3.warmup_steps, 10'000);
  EXPECT_EQ(file.td3.exploration_noise, 0.1f);
  EXPECT_EQ(file.td3.actor_lr, 1e-3);
  EXPECT_EQ(file.td3.actor_hidden, (std::vector<int>{400, 300}));
}

TEST(TrainConfig, JsonFormIsValidAndExact) {
  TrainingConfig c = pendulumTrainingConfig();
  c.td3.encoder = nn::ConvEncoder{};
  c.td3.encoder->bins = 20;
  const nn::JsonValue v = nn::JsonValue::parse(trainingConfigJson(c), "config json");
  EXPECT_EQ(v.find("td3")->find("gamma")->numberText(), "0.98");
  EXPECT_EQ(static_cast<float>(v.find("td3")->find("gamma")->asDouble()), 0.98f);
  EXPECT_EQ(v.find("td3")->find("actor_lr")->numberText(), "0.001");
  EXPECT_EQ(v.find("td3")->find("encoder")->find("bins")->integer(), 20);
  EXPECT_EQ(v.find("trainer")->find("steps")->integer(), 20'000);
  EXPECT_EQ(v.find("env")->asString(), "type: pendulum");
}

TEST(TrainConfig, ARepeatedKeyIsAnErrorNotASilentlyIgnoredValue) {
  EXPECT_THROW(parseTrainingConfig("td3: {gamma: 0.9}\ntd3: {gamma: 0.5}\nenv: {type: pendulum}\n",
                                   "dup.yaml", "."),
               hybridnav::core::InputError);
  EXPECT_THROW(parseTrainingConfig("trainer:\n  steps: 10\n  steps: 20\nenv: {type: pendulum}\n",
                                   "dup.yaml", "."),
               hybridnav::core::InputError);
}
