#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/algorithms/td3.hpp"
#include "hybridnav/learning/buffers/replay_buffer.hpp"

using namespace hybridnav::learning;
namespace nn = hybridnav::nn;
using hybridnav::core::InputError;
using hybridnav::core::Rng;

namespace {

/// Linear actor a = tanh(W s + b) and linear critics Q = w . [s; a] + c (no hidden layers).
Td3Config linearConfig() {
  Td3Config config;
  config.actor_hidden = {};
  config.critic_hidden = {};
  return config;
}

Batch constantBatch(int n, const Eigen::Vector2f& next_obs) {
  Batch b;
  b.resize(2, 1, n);
  b.obs.setZero();
  b.action.setZero();
  b.reward.setZero();
  b.next_obs.colwise() = next_obs;
  b.terminated.setZero();
  b.truncated.setZero();
  return b;
}

ReplayBuffer randomBuffer(int obs_dim, int action_dim, int n, Rng& rng) {
  ReplayBuffer buffer(obs_dim, action_dim, n);
  Eigen::VectorXf o(obs_dim), a(action_dim), o2(obs_dim);
  for (int i = 0; i < n; ++i) {
    for (auto& v : o) v = static_cast<float>(rng.normal());
    for (auto& v : a) v = static_cast<float>(rng.uniform(-1, 1));
    for (auto& v : o2) v = static_cast<float>(rng.normal());
    buffer.add(o, a, static_cast<float>(rng.normal()), o2, rng.bernoulli(0.1), false);
  }
  return buffer;
}

std::string thrownMessage(const Td3Config& config) {
  try {
    config.validate();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Td3Target, ClippedDoubleQTakesTheMinimumAndMasksTerminalStates) {
  const Eigen::RowVector3f reward(1.0f, -2.0f, 0.5f);
  const Eigen::RowVector3f terminated(0.0f, 1.0f, 0.0f);
  Eigen::MatrixXf next_q(2, 3);
  next_q << 10.0f, 3.0f, -4.0f,  //
      8.0f, 5.0f, -1.0f;
  Eigen::RowVectorXf y;
  clippedDoubleQTarget(reward, terminated, next_q, 0.9f, y);
  EXPECT_FLOAT_EQ(y[0], 1.0f + 0.9f * 8.0f);
  EXPECT_FLOAT_EQ(y[1], -2.0f);
  EXPECT_FLOAT_EQ(y[2], 0.5f + 0.9f * -4.0f);
  clippedDoubleQTarget(reward, terminated, next_q.topRows(1), 0.9f, y);  // one critic: DDPG
  EXPECT_FLOAT_EQ(y[0], 1.0f + 0.9f * 10.0f);
}

TEST(Td3Target, AgentTargetOnHandSetNetworksBootstrapsTruncatedButNotTerminated) {
  Td3Config config = linearConfig();
  config.target_noise = 0.0f;
  config.gamma = 0.9f;
  Td3Agent agent(2, 1, config, 1);
  agent.actorTarget().params() << 0.0f, 0.0f, std::atanh(0.5f);  // a' = 0.5 everywhere
  agent.criticTarget(0).params() << 1.0f, 0.0f, 2.0f, 0.0f;      // Q1 = s0 + 2 a
  agent.criticTarget(1).params() << 0.0f, 1.0f, -2.0f, 1.0f;     // Q2 = s1 - 2 a + 1
  Batch b;
  b.resize(2, 1, 3);
  b.next_obs << 1.0f, 4.0f, 2.0f,  //
      5.0f, 3.0f, 2.0f;
  b.reward << 0.5f, 1.0f, -1.0f;
  b.terminated << 0.0f, 0.0f, 1.0f;
  b.truncated << 0.0f, 1.0f, 0.0f;
  b.obs.setZero();
  b.action.setZero();
  // Q1' = (2, 5, 3), Q2' = (5, 3, 2): minima (2, 3, 2).
  const Eigen::RowVectorXf y = agent.computeTarget(b);
  EXPECT_NEAR(y[0], 0.5f + 0.9f * 2.0f, 1e-5f);
  EXPECT_NEAR(y[1], 1.0f + 0.9f * 3.0f, 1e-5f);  // time limit: still bootstraps
  EXPECT_NEAR(y[2], -1.0f, 1e-6f);               // terminal: reward only
}

TEST(Td3Target, SmoothingNoiseIsClippedGaussianDrawnPerSample) {
  // a' = 0 and Q1' = Q2' = a, r = 0, gamma = 1: the target is the smoothing noise itself.
  Td3Config config = linearConfig();
  config.target_noise = 0.2f;
  config.target_noise_clip = 0.3f;
  config.gamma = 1.0f;
  Td3Agent agent(2, 1, config, 2);
  agent.actorTarget().params().setZero();
  agent.criticTarget(0).params() << 0.0f, 0.0f, 1.0f, 0.0f;
  agent.criticTarget(1).params() << 0.0f, 0.0f, 1.0f, 0.0f;
  const int n = 20000;
  const Eigen::RowVectorXf y = agent.computeTarget(constantBatch(n, {0.3f, -0.7f}));
  EXPECT_LE(y.cwiseAbs().maxCoeff(), 0.3f);
  const double mean = y.cast<double>().mean();
  const double sd = std::sqrt((y.cast<double>().array() - mean).square().mean());
  const double clipped = (y.array().abs() >= 0.3f).cast<double>().mean();
  // N(0, 0.2) clipped at 1.5 sd: mass 0.1336 at the clips, sd 0.1765 (closed form).
  EXPECT_NEAR(mean, 0.0, 4 * 0.1765 / std::sqrt(n));
  EXPECT_NEAR(sd, 0.1765, 0.005);
  EXPECT_NEAR(clipped, 0.1336, 0.01);
  std::set<float> distinct(y.data(), y.data() + n);
  EXPECT_GT(distinct.size(), static_cast<std::size_t>(0.8 * n));
}

TEST(Td3Target, SmoothedActionIsClippedToTheActionRange) {
  Td3Config config = linearConfig();
  config.target_noise = 0.2f;
  config.target_noise_clip = 0.5f;
  config.gamma = 1.0f;
  Td3Agent agent(2, 1, config, 3);
  agent.actorTarget().params() << 0.0f, 0.0f, std::atanh(0.9f);  // a' = 0.9
  agent.criticTarget(0).params() << 0.0f, 0.0f, 1.0f, 0.0f;
  agent.criticTarget(1).params() << 0.0f, 0.0f, 1.0f, 0.0f;
  const Eigen::RowVectorXf y = agent.computeTarget(constantBatch(5000, {0.0f, 0.0f}));
  EXPECT_FLOAT_EQ(y.maxCoeff(), 1.0f);  // 0.9 + noise > 1 happens, and is clipped
  EXPECT_GE(y.minCoeff(), 0.9f - 0.5f - 1e-6f);
}

TEST(Td3Agent, DdpgIsOneCriticWithoutSmoothingAndNoDelay) {
  const Td3Config config = Td3Config::ddpg();
  Td3Agent agent(3, 2, config, 4);
  EXPECT_EQ(agent.numCritics(), 1);
  Rng rng(5);
  ReplayBuffer buffer = randomBuffer(3, 2, 100, rng);
  Batch b = buffer.sample(32, rng);
  const Eigen::RowVectorXf y1 = agent.computeTarget(b);
  const Eigen::RowVectorXf y2 = agent.computeTarget(b);
  EXPECT_EQ(y1, y2);  // no noise drawn
  const Eigen::VectorXf actor_before = agent.actor().params();
  const Td3UpdateInfo info = agent.update(b);
  EXPECT_TRUE(info.actor_loss.has_value());
  EXPECT_NE(agent.actor().params(), actor_before);
}

TEST(Td3Agent, ActorAndTargetsMoveOnlyEveryPolicyDelayUpdates) {
  Td3Config config;
  config.actor_hidden = {16};
  config.critic_hidden = {16};
  config.policy_delay = 2;
  Td3Agent agent(3, 1, config, 6);
  Rng rng(7);
  ReplayBuffer buffer = randomBuffer(3, 1, 200, rng);
  Batch b;
  const Eigen::VectorXf actor0 = agent.actor().params();
  const Eigen::VectorXf critic0 = agent.critic(0).params();
  const Eigen::VectorXf actor_target0 = agent.actorTarget().params();
  const Eigen::VectorXf critic_target0 = agent.criticTarget(1).params();
  buffer.sample(32, rng, b);
  EXPECT_FALSE(agent.update(b).actor_loss.has_value());
  EXPECT_EQ(agent.actor().params(), actor0);
  EXPECT_EQ(agent.actorTarget().params(), actor_target0);
  EXPECT_EQ(agent.criticTarget(1).params(), critic_target0);
  EXPECT_NE(agent.critic(0).params(), critic0);
  buffer.sample(32, rng, b);
  EXPECT_TRUE(agent.update(b).actor_loss.has_value());
  EXPECT_NE(agent.actor().params(), actor0);
  // Targets moved tau of the way: target = tau * net + (1 - tau) * old target.
  const Eigen::VectorXf expected =
      config.tau * agent.critic(1).params() + (1.0f - config.tau) * critic_target0;
  EXPECT_LT((agent.criticTarget(1).params() - expected).cwiseAbs().maxCoeff(), 1e-6f);
  EXPECT_EQ(agent.criticOptimizer(0).steps(), 2);
  EXPECT_EQ(agent.actorOptimizer().steps(), 1);
}

TEST(Td3Agent, CriticStepReducesTheTdErrorAndActorStepRaisesQ) {
  Td3Config config;
  config.actor_hidden = {32, 32};
  config.critic_hidden = {32, 32};
  config.target_noise = 0.0f;  // the same target before and after
  config.policy_delay = 1;
  config.actor_lr = 1e-4;
  config.critic_lr = 1e-4;
  Td3Agent agent(4, 2, config, 8);
  Rng rng(9);
  ReplayBuffer buffer = randomBuffer(4, 2, 500, rng);
  const Batch b = buffer.sample(128, rng);
  const Eigen::RowVectorXf y = agent.computeTarget(b);
  Eigen::MatrixXf sa(6, b.size());
  sa << b.obs, b.action;
  const float before = (agent.critic(0).forward(sa) - y).squaredNorm();
  nn::Mlp actor_before = agent.actor();
  agent.update(b);
  EXPECT_LT((agent.critic(0).forward(sa) - y).squaredNorm(), before);
  // The actor step used the updated critic 1: against it, the new policy scores higher.
  Eigen::MatrixXf s_old(6, b.size()), s_new(6, b.size());
  s_old << b.obs, actor_before.forward(b.obs);
  s_new << b.obs, agent.actor().forward(b.obs);
  const float q_old = agent.critic(0).forward(s_old).mean();
  const float q_new = agent.critic(0).forward(s_new).mean();
  EXPECT_GT(q_new, q_old);
}

TEST(Td3Agent, SameSeedSameParametersAfterUpdates) {
  Td3Config config;
  config.actor_hidden = {24, 24};
  config.critic_hidden = {24, 24};
  const auto run = [&](std::uint64_t seed) {
    Td3Agent agent(5, 2, config, seed);
    Rng rng(10);
    ReplayBuffer buffer = randomBuffer(5, 2, 300, rng);
    Batch b;
    for (int i = 0; i < 7; ++i) {
      buffer.sample(64, rng, b);
      agent.update(b);
    }
    Eigen::VectorXf all(agent.actor().numParams() + 2 * agent.critic(0).numParams() +
                        agent.actorTarget().numParams());
    all << agent.actor().params(), agent.critic(0).params(), agent.critic(1).params(),
        agent.actorTarget().params();
    return all;
  };
  const Eigen::VectorXf a = run(11), b = run(11), c = run(12);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(Td3Agent, ExplorationNoiseDecaysLinearlyAndStaysInRange) {
  Td3Config config = linearConfig();
  config.exploration_noise = 1.0f;
  config.exploration_noise_final = 0.1f;
  config.exploration_decay_steps = 1000;
  Td3Agent agent(2, 1, config, 13);
  EXPECT_FLOAT_EQ(agent.explorationSigma(0), 1.0f);
  EXPECT_FLOAT_EQ(agent.explorationSigma(500), 0.55f);
  EXPECT_FLOAT_EQ(agent.explorationSigma(1000), 0.1f);
  EXPECT_FLOAT_EQ(agent.explorationSigma(100000), 0.1f);
  // At sigma 0.1 around pi(s) = 0: mean 0, sd 0.1; at sigma 1 some draws hit the clip.
  agent.actor().params().setZero();
  const Eigen::Vector2f s(0.5f, 0.5f);
  const int n = 20000;
  double sum = 0, sq = 0;
  for (int i = 0; i < n; ++i) {
    const float a = agent.explore(s, 2000)[0];
    sum += a;
    sq += a * a;
  }
  EXPECT_NEAR(sum / n, 0.0, 4 * 0.1 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sq / n), 0.1, 0.004);
  float lo = 0, hi = 0;
  for (int i = 0; i < 2000; ++i) {
    const float a = agent.explore(s, 0)[0];
    lo = std::min(lo, a);
    hi = std::max(hi, a);
  }
  EXPECT_EQ(lo, -1.0f);
  EXPECT_EQ(hi, 1.0f);
  for (int i = 0; i < 100; ++i) EXPECT_LE(std::abs(agent.randomAction()[0]), 1.0f);
}

TEST(Td3Agent, ConvEncoderNetworksTakeScansPlusPassthrough) {
  Td3Config config;
  config.actor_hidden = {32};
  config.critic_hidden = {32};
  nn::ConvEncoder encoder;
  encoder.channels = 2;  // two stacked frames
  encoder.bins = 20;
  encoder.stages = {{4, 5, 2}, {4, 3, 1}};
  config.encoder = encoder;
  const int obs_dim = 2 * 20 + 3;  // scans, then goal distance, cos, sin
  Td3Agent agent(obs_dim, 2, config, 14);
  EXPECT_TRUE(std::holds_alternative<nn::Conv1d>(agent.actor().layers().front()));
  EXPECT_EQ(std::get<nn::Conv1d>(agent.actor().layers().front()).passthrough, 3);
  EXPECT_EQ(std::get<nn::Conv1d>(agent.critic(0).layers().front()).passthrough, 3 + 2);
  Rng rng(15);
  ReplayBuffer buffer = randomBuffer(obs_dim, 2, 100, rng);
  const Td3UpdateInfo info = agent.update(buffer.sample(16, rng));
  EXPECT_TRUE(std::isfinite(info.critic_loss));
  const Eigen::VectorXf a = agent.act(buffer.observations().col(0));
  EXPECT_EQ(a.size(), 2);
  EXPECT_LE(a.cwiseAbs().maxCoeff(), 1.0f);
  config.encoder->bins = 30;  // reads more rows than the observation has
  EXPECT_THROW(Td3Agent(obs_dim, 2, config, 1), InputError);
}

TEST(Td3Config, ValidateNamesTheBadField) {
  EXPECT_NO_THROW(Td3Config{}.validate());
  EXPECT_NO_THROW(Td3Config::ddpg().validate());
  Td3Config c;
  c.gamma = 1.5f;
  EXPECT_NE(thrownMessage(c).find("td3.gamma"), std::string::npos);
  c = {};
  c.tau = 0.0f;
  EXPECT_NE(thrownMessage(c).find("td3.tau"), std::string::npos);
  c = {};
  c.policy_delay = 0;
  EXPECT_NE(thrownMessage(c).find("td3.policy_delay"), std::string::npos);
  c = {};
  c.num_critics = 0;
  EXPECT_NE(thrownMessage(c).find("td3.num_critics"), std::string::npos);
  c = {};
  c.target_noise = -0.1f;
  EXPECT_NE(thrownMessage(c).find("td3.target_noise"), std::string::npos);
  c = {};
  c.actor_hidden = {64, 0};
  EXPECT_NE(thrownMessage(c).find("td3.actor_hidden"), std::string::npos);
  c = {};
  c.batch_size = 0;
  EXPECT_NE(thrownMessage(c).find("td3.batch_size"), std::string::npos);
  c = {};
  c.adam_beta2 = 1.0;
  EXPECT_NE(thrownMessage(c).find("td3.adam_beta2"), std::string::npos);
  EXPECT_THROW(Td3Agent(0, 1, Td3Config{}, 1), InputError);
}

TEST(Td3Agent, EachNetworkHasItsOwnAdamWithTheConfiguredSettings) {
  Td3Config config = linearConfig();
  config.actor_lr = 3e-4;
  config.critic_lr = 1e-3;
  Td3Agent agent(2, 1, config, 16);
  ASSERT_EQ(agent.numCritics(), 2);
  EXPECT_EQ(agent.actorOptimizer().config().lr, 3e-4);
  EXPECT_EQ(agent.criticOptimizer(1).config().lr, 1e-3);
  EXPECT_EQ(agent.criticOptimizer(0).config().beta2, 0.999);  // not rounded through float
  EXPECT_NE(&agent.criticOptimizer(0), &agent.criticOptimizer(1));
  EXPECT_EQ(agent.criticOptimizer(0).firstMoment().size(), agent.critic(0).numParams());
}
