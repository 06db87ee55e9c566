#include <gtest/gtest.h>

#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/algorithms/recurrent_td3.hpp"
#include "hybridnav/learning/envs/pendulum.hpp"
#include "hybridnav/learning/training/train_loop.hpp"

using namespace hybridnav::learning;
using hybridnav::core::InputError;
using hybridnav::core::Rng;

namespace {

RecurrentTd3Config smallConfig() {
  RecurrentTd3Config c;
  c.recurrent_hidden = 8;
  c.actor_hidden = {16};
  c.critic_hidden = {16};
  c.batch_size = 6;
  c.burn_in = 3;
  c.train_length = 4;
  return c;
}

/// Random transitions in episodes of 9 steps (every third one terminated, the others truncated).
SequenceReplay randomReplay(int obs_dim, int action_dim, int n, Rng& rng) {
  SequenceReplay replay(obs_dim, action_dim, n);
  Eigen::VectorXf o(obs_dim), a(action_dim), o2(obs_dim);
  for (auto& v : o) v = static_cast<float>(rng.normal());
  for (int i = 0; i < n; ++i) {
    for (auto& v : a) v = static_cast<float>(rng.uniform(-1, 1));
    for (auto& v : o2) v = static_cast<float>(rng.normal());
    const bool end = i % 9 == 8;
    replay.add(o, a, static_cast<float>(rng.normal()), o2, end && i % 27 == 8, end && i % 27 != 8);
    o = o2;
  }
  return replay;
}

std::string thrownMessage(const RecurrentTd3Config& config) {
  try {
    config.validate();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// Pendulum-v1 observed through (cos theta, sin theta) only: the angular velocity, which a
/// swing-up needs, is hidden, so a policy must infer it from the observations it has seen.
class HiddenVelocityPendulum : public Environment {
 public:
  int observationDim() const override { return 2; }
  int actionDim() const override { return 1; }
  Eigen::VectorXf reset(std::uint64_t seed) override { return env_.reset(seed).head(2); }
  StepResult step(const Eigen::Ref<const Eigen::VectorXf>& action) override {
    StepResult s = env_.step(action);
    s.obs = s.obs.head(2).eval();
    return s;
  }

 private:
  PendulumEnv env_;
};

}  // namespace

TEST(RecurrentTd3Config, ValidateNamesTheField) {
  RecurrentTd3Config c;
  EXPECT_EQ(thrownMessage(c), "");
  c.burn_in = -1;
  EXPECT_NE(thrownMessage(c).find("recurrent_td3.burn_in"), std::string::npos);
  c = {};
  c.train_length = 0;
  EXPECT_NE(thrownMessage(c).find("recurrent_td3.train_length"), std::string::npos);
  c = {};
  c.recurrent_hidden = 0;
  EXPECT_NE(thrownMessage(c).find("recurrent_td3.recurrent_hidden"), std::string::npos);
  c = {};
  c.tau = 0.0f;
  EXPECT_NE(thrownMessage(c).find("recurrent_td3.tau"), std::string::npos);
  c = smallConfig();
  c.recurrent_rows = 5;
  EXPECT_THROW(RecurrentTd3Agent(4, 1, c, 0), InputError);
}

TEST(RecurrentTd3, NetworksReadTheRecurrentRowsAndPassTheRestToTheHeads) {
  RecurrentTd3Config c = smallConfig();
  c.recurrent_rows = 3;  // e.g. scan bins; 2 goal rows pass beside
  const RecurrentTd3Agent agent(5, 2, c, 1);
  EXPECT_EQ(agent.actor().recurrent().inputDim(), 3);
  EXPECT_EQ(agent.actor().passthroughRows(), 2);
  EXPECT_EQ(agent.critic(1).recurrent().inputDim(), 3);
  EXPECT_EQ(agent.critic(1).passthroughRows(), 2 + 2);  // goal and action
  EXPECT_EQ(agent.numCritics(), 2);
  EXPECT_EQ(agent.actorTarget().head().params(), agent.actor().head().params());
  EXPECT_NE(agent.critic(0).head().params(), agent.critic(1).head().params());
}

TEST(RecurrentTd3, ActCarriesTheStateAndResetsWithIt) {
  RecurrentTd3Agent agent(3, 1, smallConfig(), 2);
  const Eigen::Vector3f o(0.3f, -0.2f, 1.0f);
  RecurrentTd3Agent::State s = agent.initialState();
  const Eigen::VectorXf first = agent.act(o, s);
  const Eigen::VectorXf second = agent.act(o, s);
  EXPECT_NE(first, second);  // same observation, different memory
  RecurrentTd3Agent::State fresh = agent.initialState();
  EXPECT_EQ(agent.act(o, fresh), first);
  EXPECT_LE(first.cwiseAbs().maxCoeff(), 1.0f);
}

TEST(RecurrentTd3, SameSeedSameUpdates) {
  Rng rng(3);
  const SequenceReplay replay = randomReplay(3, 2, 200, rng);
  RecurrentTd3Agent a(3, 2, smallConfig(), 4), b(3, 2, smallConfig(), 4);
  Rng ra(5), rb(5);
  SequenceBatch x, y;
  for (int i = 0; i < 4; ++i) {
    replay.sample(6, 3, 4, ra, x);
    replay.sample(6, 3, 4, rb, y);
    const Td3UpdateInfo ia = a.update(x), ib = b.update(y);
    EXPECT_EQ(ia.critic_loss, ib.critic_loss);
    EXPECT_EQ(ia.actor_loss.has_value(), i % 2 == 1);  // policy delay 2
  }
  EXPECT_EQ(a.actor().recurrent().params(), b.actor().recurrent().params());
  EXPECT_EQ(a.critic(1).head().params(), b.critic(1).head().params());
  EXPECT_EQ(a.updates(), 4);
}

TEST(RecurrentTd3, PaddingDoesNotEnterTheUpdate) {
  Rng rng(6);
  const SequenceReplay replay = randomReplay(3, 1, 60, rng);
  SequenceBatch batch;
  replay.sample(6, 3, 4, rng, batch);
  ASSERT_LT(batch.mask.sum(), batch.mask.size()) << "the sample should contain padding";
  SequenceBatch noisy = batch;
  for (Eigen::Index j = 0; j < noisy.mask.size(); ++j)
    if (noisy.mask[j] == 0.0f) {
      noisy.reward[j] = 1e3f;
      noisy.action(0, j) = 0.7f;
      noisy.terminated[j] = 1.0f;
    }
  for (Eigen::Index j = 0; j < noisy.observed.size(); ++j)
    if (noisy.observed[j] == 0.0f) noisy.obs.col(j).setConstant(5.0f);
  RecurrentTd3Config c = smallConfig();
  c.policy_delay = 1;
  RecurrentTd3Agent a(3, 1, c, 7), b(3, 1, c, 7);
  const Td3UpdateInfo ia = a.update(batch), ib = b.update(noisy);
  EXPECT_FLOAT_EQ(ia.critic_loss, ib.critic_loss);
  EXPECT_FLOAT_EQ(*ia.actor_loss, *ib.actor_loss);
  EXPECT_LT((a.critic(0).recurrent().params() - b.critic(0).recurrent().params()).norm(), 1e-6f);
  EXPECT_LT((a.actor().head().params() - b.actor().head().params()).norm(), 1e-6f);
}

TEST(RecurrentTd3, CriticsFitAnImmediateReward) {
  // gamma = 0: Q(h, a) must approach the reward, 2 everywhere.
  Rng rng(8);
  SequenceReplay replay(2, 1, 300);
  for (int i = 0; i < 300; ++i)
    replay.add(Eigen::Vector2f(float(rng.normal()), float(rng.normal())),
               Eigen::VectorXf::Constant(1, float(rng.uniform(-1, 1))), 2.0f,
               Eigen::Vector2f::Zero(), false, i % 20 == 19);
  RecurrentTd3Config c = smallConfig();
  c.gamma = 0.0f;
  c.critic_lr = 3e-3;
  RecurrentTd3Agent agent(2, 1, c, 9);
  SequenceBatch batch;
  Td3UpdateInfo first, last;
  for (int i = 0; i < 300; ++i) {
    replay.sample(8, 3, 4, rng, batch);
    (i == 0 ? first : last) = agent.update(batch);
  }
  EXPECT_FLOAT_EQ(first.mean_target, 2.0f);
  EXPECT_GT(first.critic_loss, 1.0f);
  EXPECT_LT(last.critic_loss, 0.01f);
  EXPECT_NEAR(last.mean_q, 2.0f, 0.1f);
}

TEST(RecurrentTd3, ActorStepAscendsTheCritic) {
  // Critics frozen (learning rate 0): repeated actor steps on one batch must raise Q1(h, pi(h)).
  Rng rng(10);
  const SequenceReplay replay = randomReplay(3, 2, 100, rng);
  SequenceBatch batch;
  replay.sample(8, 3, 4, rng, batch);
  RecurrentTd3Config c = smallConfig();
  c.policy_delay = 1;
  c.critic_lr = 0.0;
  c.actor_lr = 1e-2;
  RecurrentTd3Agent agent(3, 2, c, 11);
  const float before = *agent.update(batch).actor_loss;
  float after = before;
  for (int i = 0; i < 20; ++i) after = *agent.update(batch).actor_loss;
  EXPECT_LT(after, before - 0.05f * std::abs(before));
}

TEST(RecurrentTd3, RejectsABatchOfOtherShape) {
  Rng rng(12);
  const SequenceReplay replay = randomReplay(4, 1, 50, rng);
  SequenceBatch batch;
  replay.sample(4, 2, 3, rng, batch);
  RecurrentTd3Agent agent(3, 1, smallConfig(), 0);
  EXPECT_THROW(agent.update(batch), InputError);
}

TEST(RecurrentTd3Training, SameSeedSameRun) {
  RecurrentTd3Config c = smallConfig();
  c.warmup_steps = 150;
  HiddenVelocityPendulum env, eval_env;
  const TrainResult a = trainRecurrentTd3(env, eval_env, c, 400, 5, 2);
  const TrainResult b = trainRecurrentTd3(env, eval_env, c, 400, 5, 2);
  const TrainResult d = trainRecurrentTd3(env, eval_env, c, 400, 6, 2);
  EXPECT_EQ(a.episode_returns, b.episode_returns);
  EXPECT_EQ(a.final_eval.returns, b.final_eval.returns);
  EXPECT_NE(a.final_eval.returns, d.final_eval.returns);
  EXPECT_EQ(a.updates, 250);
  EXPECT_EQ(a.episode_returns.size(), 2u);
}

TEST(RecurrentTd3Training, LstmSwingsUpThePendulumWhoseVelocityFeedForwardCannotSee) {
  // With (cos theta, sin theta) only, a feed-forward TD3 policy cannot tell which way the
  // pendulum swings and stays near an untrained score (about -1200); the LSTM agent infers the
  // velocity from what it has seen. Same budget for both: 12000 steps (1000 random), one update
  // per step of 256 trained transitions (16 sequences of 8 burn-in + 16 trained steps), 64-64
  // heads. On seeds 1-4: LSTM -234, -253, -167, -711; feed-forward -1262, -1367, -1230, -1046.
  HiddenVelocityPendulum env, eval_env;
  Td3Config ff = pendulumZooConfig();
  ff.actor_hidden = {64, 64};
  ff.critic_hidden = {64, 64};
  ff.warmup_steps = 1000;
  ff.batch_size = 256;
  ff.train_freq = 1;
  ff.gradient_steps = 1;
  RecurrentTd3Config rec;
  rec.gamma = ff.gamma;
  rec.recurrent_hidden = 32;
  rec.actor_hidden = {64, 64};
  rec.critic_hidden = {64, 64};
  rec.warmup_steps = 1000;
  rec.batch_size = 16;
  rec.burn_in = 8;
  rec.train_length = 16;
  const TrainResult feed_forward = trainTd3(env, eval_env, ff, 12000, 1);
  const TrainResult recurrent = trainRecurrentTd3(env, eval_env, rec, 12000, 1);
  EXPECT_EQ(recurrent.updates, feed_forward.updates);
  EXPECT_LT(feed_forward.final_eval.mean_return, -900.0);
  EXPECT_GT(recurrent.final_eval.mean_return, -600.0);
  EXPECT_GT(recurrent.final_eval.mean_return, feed_forward.final_eval.mean_return + 500.0);
}
