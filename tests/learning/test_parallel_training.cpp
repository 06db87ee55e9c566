// Lock-step training on several environment copies and threads: the worker pool, gradient
// chunks, and bit-identical runs for any number of workers, resumed or not.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/algorithms/td3.hpp"
#include "hybridnav/learning/buffers/replay_buffer.hpp"
#include "hybridnav/learning/buffers/rollouts.hpp"
#include "hybridnav/learning/envs/pendulum.hpp"
#include "hybridnav/learning/training/td3_trainer.hpp"
#include "hybridnav/learning/training/train_config.hpp"
#include "hybridnav/learning/training/train_loop.hpp"
#include "hybridnav/nn/safetensors.hpp"
#include "hybridnav/nn/worker_pool.hpp"

using namespace hybridnav::learning;
namespace nn = hybridnav::nn;
using hybridnav::core::InputError;
using hybridnav::core::Rng;

namespace {

bool sameBits(const Eigen::VectorXf& a, const Eigen::VectorXf& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(float) * static_cast<std::size_t>(a.size())) == 0;
}

void expectSameNetworks(const Td3Agent& x, const Td3Agent& y) {
  EXPECT_TRUE(sameBits(x.actor().params(), y.actor().params()));
  EXPECT_TRUE(sameBits(x.actorTarget().params(), y.actorTarget().params()));
  for (int k = 0; k < x.numCritics(); ++k) {
    EXPECT_TRUE(sameBits(x.critic(k).params(), y.critic(k).params())) << k;
    EXPECT_TRUE(sameBits(x.criticTarget(k).params(), y.criticTarget(k).params())) << k;
    EXPECT_TRUE(sameBits(x.criticOptimizer(k).secondMoment(), y.criticOptimizer(k).secondMoment()));
  }
  EXPECT_EQ(x.updates(), y.updates());
}

/// Pendulum with small networks on three environment copies, gradients in two chunks.
TrainingConfig lockStepConfig(std::int64_t steps, int workers) {
  TrainingConfig c;
  c.td3 = pendulumZooConfig();
  c.td3.actor_hidden = {16};
  c.td3.critic_hidden = {16, 8};
  c.td3.batch_size = 32;
  c.td3.buffer_size = 400;
  c.td3.warmup_steps = 100;
  c.td3.train_freq = 2;
  c.td3.gradient_steps = 3;
  c.td3.gradient_chunks = 2;
  c.trainer.steps = steps;
  c.trainer.eval_every = 150;
  c.trainer.eval_episodes = 2;
  c.trainer.log_every = 50;
  c.trainer.seed = 5;
  c.trainer.envs = 3;
  c.trainer.workers = workers;
  c.env_yaml = "type: pendulum";
  return c;
}

Batch randomBatch(int obs, int act, int n, Rng& rng) {
  Batch b;
  b.resize(obs, act, n);
  for (Eigen::Index i = 0; i < b.obs.size(); ++i) b.obs.data()[i] = float(rng.normal());
  for (Eigen::Index i = 0; i < b.next_obs.size(); ++i) b.next_obs.data()[i] = float(rng.normal());
  for (Eigen::Index i = 0; i < b.action.size(); ++i)
    b.action.data()[i] = float(rng.uniform(-1.0, 1.0));
  for (int j = 0; j < n; ++j) {
    b.reward[j] = float(rng.normal());
    b.terminated[j] = rng.bernoulli(0.2) ? 1.0f : 0.0f;
    b.truncated[j] = 0.0f;
  }
  return b;
}

}  // namespace

TEST(GradientChunks, SumToTheWholeBatchGradientAndIgnoreTheThreadCount) {
  // The same update with the batch in 1, 2 and 4 parts: the parameters agree to float
  // rounding, and 4 parts on 1 or 3 threads agree bit for bit.
  Td3Config config;
  config.actor_hidden = {24, 16};
  config.critic_hidden = {24, 16};
  config.batch_size = 40;
  config.policy_delay = 1;
  Rng data(3);
  const Batch b = randomBatch(6, 2, 40, data);
  std::vector<Td3Agent> agents;
  for (int chunks : {1, 2, 4, 4}) {
    config.gradient_chunks = chunks;
    agents.emplace_back(6, 2, config, 17);
  }
  nn::WorkerPool pool(3);
  for (int u = 0; u < 3; ++u) {
    agents[0].update(b);
    agents[1].update(b, &pool);
    agents[2].update(b);
    agents[3].update(b, &pool);
  }
  expectSameNetworks(agents[2], agents[3]);
  for (int k : {1, 2}) {
    const Eigen::VectorXf& whole = agents[0].actor().params();
    const Eigen::VectorXf& parts = agents[k].actor().params();
    EXPECT_LT((whole - parts).cwiseAbs().maxCoeff(), 1e-5f) << k;
    EXPECT_LT((agents[0].critic(1).params() - agents[k].critic(1).params()).cwiseAbs().maxCoeff(),
              1e-5f)
        << k;
    EXPECT_FALSE(sameBits(whole, agents[0].actorTarget().params()));  // it did learn
  }
  config.gradient_chunks = 41;
  EXPECT_THROW(Td3Agent(6, 2, config, 1), InputError);  // more parts than samples
}

TEST(LockStepTraining, OneTwoAndThreeWorkersGiveTheSameRun) {
  Td3Trainer one(lockStepConfig(620, 1)), two(lockStepConfig(620, 2)),
      three(lockStepConfig(620, 3));
  const TrainerResult a = one.run(), b = two.run(), c = three.run();
  expectSameNetworks(one.agent(), two.agent());
  expectSameNetworks(one.agent(), three.agent());
  EXPECT_EQ(a.final_eval.returns, b.final_eval.returns);
  EXPECT_EQ(a.final_eval.returns, c.final_eval.returns);
  // The same step and update counts as one environment: 3 per 2 steps past the warm-up.
  EXPECT_EQ(a.steps, 620);
  EXPECT_EQ(a.updates, 3 * (620 - 100) / 2);
  EXPECT_EQ(a.episodes, 3);  // three copies of 206-207 steps each, 200-step episodes
}

TEST(LockStepTraining, StepsThatAreNoMultipleOfTheCopiesEndOnTheExactStep) {
  Td3Trainer t(lockStepConfig(251, 2));
  const TrainerResult r = t.run();
  EXPECT_EQ(r.steps, 251);
  EXPECT_EQ(t.buffer().size(), 251);
  EXPECT_EQ(r.updates, 3 * ((251 - 100) / 2));
}

TEST(LockStepTraining, ResumeContinuesBitForBitWithEveryCopyMidEpisode) {
  const auto dir = std::filesystem::temp_directory_path() / "hybridnav_lockstep_resume";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  Td3Trainer straight(lockStepConfig(450, 2));
  straight.run();

  TrainingConfig first = lockStepConfig(225, 1);  // each copy 75 steps into its second episode
  first.trainer.checkpoint = dir / "run.ckpt";
  Td3Trainer(first).run();
  const nn::SafeTensors st = nn::SafeTensors::load(dir / "run.ckpt");
  EXPECT_EQ(st.read<std::int64_t>("trainer.envs", {})[0], 3);
  EXPECT_EQ(st.require("slot2.episode_actions").shape, (std::vector<std::int64_t>{75, 1}));

  Td3Trainer resumed(lockStepConfig(450, 3));
  resumed.resume(dir / "run.ckpt");
  resumed.run();
  expectSameNetworks(straight.agent(), resumed.agent());
  EXPECT_EQ(straight.episodes(), resumed.episodes());

  TrainingConfig fewer = lockStepConfig(450, 1);
  fewer.trainer.envs = 2;
  Td3Trainer other(fewer);
  try {
    other.resume(dir / "run.ckpt");
    FAIL() << "resumed with another number of environment copies";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("trainer.envs = 3"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(LockStepTraining, OneCopyIsTheClassicLoopAndRefusesUncopyableEnvironments) {
  // envs = 1 with one chunk is the one-environment loop, whatever the worker count.
  TrainingConfig c = lockStepConfig(300, 1);
  c.trainer.envs = 1;
  c.td3.gradient_chunks = 1;
  TrainingConfig d = c;
  d.trainer.workers = 2;
  Td3Trainer a(c), b(d);
  a.run();
  b.run();
  expectSameNetworks(a.agent(), b.agent());

  EnvironmentHandle h;
  h.train = std::make_unique<PendulumEnv>();
  h.eval = std::make_unique<PendulumEnv>();
  h.spec_json = R"({"env":"pendulum","observation_dim":3,"action_dim":1})";
  EXPECT_THROW(Td3Trainer(lockStepConfig(300, 1), std::move(h)), InputError);  // no make_train
}

TEST(Rollouts, StepRepliesCarryTheNextEpisodeWhenOneEnds) {
  std::vector<std::unique_ptr<Environment>> envs;
  envs.push_back(std::make_unique<PendulumEnv>());
  envs.push_back(std::make_unique<PendulumEnv>());
  nn::WorkerPool pool(2);
  LocalRollouts rollouts(std::move(envs), &pool);
  const std::vector<SlotStarted> started = rollouts.start({{false, "", 7, {}}, {false, "", 8, {}}});
  PendulumEnv reference;
  EXPECT_TRUE(sameBits(started[0].obs, reference.reset(7)));
  std::vector<SlotRequest> requests(2);
  for (auto& r : requests) {
    r.action = Eigen::VectorXf::Constant(1, 0.3f);
    r.next_seed = 99;
  }
  std::vector<SlotReply> replies;
  for (int t = 0; t < 200; ++t) {
    rollouts.step(requests, replies);
    const StepResult s = reference.step(requests[0].action);
    EXPECT_TRUE(sameBits(replies[0].step.obs, s.obs)) << t;
    EXPECT_EQ(replies[0].step.truncated, t == 199);
  }
  EXPECT_TRUE(sameBits(replies[1].reset_obs, reference.reset(99)));  // Pendulum-v1: 200 steps
  // A replay rebuilds an episode mid-way.
  PendulumEnv replayed;
  const SlotStarted mid = startSlot(replayed, {false, "", 7, {0.3f, 0.3f, 0.3f}});
  PendulumEnv direct;
  direct.reset(7);
  Eigen::VectorXf obs;
  for (int t = 0; t < 3; ++t) obs = direct.step(Eigen::VectorXf::Constant(1, 0.3f)).obs;
  EXPECT_TRUE(sameBits(mid.obs, obs));
}
