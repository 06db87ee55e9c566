// PPO: GAE against a hand computation, the loss gradient against finite differences, the
// Gaussian log density, orthogonal initialisation, and a short learning run.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/algorithms/ppo.hpp"
#include "hybridnav/learning/envs/pendulum.hpp"
#include "hybridnav/learning/training/ppo_trainer.hpp"
#include "hybridnav/learning/training/train_config.hpp"

using namespace hybridnav::learning;
namespace nn = hybridnav::nn;
using hybridnav::core::InputError;
using hybridnav::core::Rng;

TEST(Gae, MatchesAHandComputationAcrossEpisodeEndsAndCopies) {
  // Two copies, three rounds: copy 0 ends its episode after round 1 (terminated: next value 0),
  // copy 1 never ends. gamma 0.5, lambda 0.5.
  const Eigen::RowVectorXf r = (Eigen::RowVectorXf(6) << 1, 2, 3, 4, 5, 6).finished();
  const Eigen::RowVectorXf v = (Eigen::RowVectorXf(6) << 0.5, 1, 1.5, 2, 2.5, 3).finished();
  // next values: copy 0: v of round 1 (1.5), 0 (terminal), bootstrap 10; copy 1: 2, 3, 20.
  const Eigen::RowVectorXf nv = (Eigen::RowVectorXf(6) << 1.5, 2, 0, 3, 10, 20).finished();
  const std::vector<std::uint8_t> ended{0, 0, 1, 0, 0, 0};
  const Eigen::RowVectorXf a = gaeAdvantages(r, v, nv, ended, 2, 0.5f, 0.5f);
  // copy 0: round 2: d = 5 + 5 - 2.5 = 7.5 -> A = 7.5; round 1 (ended): d = 3 + 0 - 1.5 = 1.5,
  // A = 1.5; round 0: d = 1 + 0.75 - 0.5 = 1.25, A = 1.25 + 0.25 * 1.5 = 1.625.
  // copy 1: round 2: d = 6 + 10 - 3 = 13; round 1: d = 4 + 1.5 - 2 = 3.5, A = 3.5 + 0.25 * 13
  // = 6.75; round 0: d = 2 + 1 - 1 = 2, A = 2 + 0.25 * 6.75 = 3.6875.
  const Eigen::RowVectorXf want =
      (Eigen::RowVectorXf(6) << 1.625f, 3.6875f, 1.5f, 6.75f, 7.5f, 13.0f).finished();
  EXPECT_LT((a - want).cwiseAbs().maxCoeff(), 1e-6f) << a;
  EXPECT_THROW(gaeAdvantages(r, v, nv, ended, 4, 0.5f, 0.5f), InputError);  // 6 % 4 != 0
}

TEST(PpoLoss, GradientMatchesFiniteDifferencesWithClippingActive) {
  Rng rng(8);
  const int obs = 4, act = 2, n = 24;
  nn::BasicMlp<double> actor(obs, nn::mlpLayers({7, 5}, act, nn::Tanh{}));
  nn::BasicMlp<double> critic(obs, nn::mlpLayers({6}, 1, nn::Tanh{}));
  for (Eigen::Index i = 0; i < actor.numParams(); ++i) actor.params()[i] = rng.normal() * 0.5;
  for (Eigen::Index i = 0; i < critic.numParams(); ++i) critic.params()[i] = rng.normal() * 0.5;
  Eigen::VectorXd log_std(act);
  log_std << -0.3, 0.2;
  PpoBatch b;
  b.obs.resize(obs, n);
  b.actions.resize(act, n);
  b.log_prob.resize(n);
  b.advantages.resize(n);
  b.returns.resize(n);
  b.values.resize(n);
  for (Eigen::Index i = 0; i < b.obs.size(); ++i) b.obs.data()[i] = float(rng.normal());
  for (Eigen::Index i = 0; i < b.actions.size(); ++i) b.actions.data()[i] = float(rng.normal());
  // Old log-probabilities far from the current ones for a third of the samples (ratios that
  // clip), close for the rest; old values both near and far from the current ones.
  const Eigen::MatrixXd mu = actor.forward(b.obs.cast<double>());
  const Eigen::MatrixXd v = critic.forward(b.obs.cast<double>());
  for (int j = 0; j < n; ++j) {
    double logp = 0;
    for (int i = 0; i < act; ++i) {
      const double z = (b.actions(i, j) - mu(i, j)) / std::exp(log_std[i]);
      logp += -0.5 * z * z - log_std[i] - 0.5 * std::log(2 * std::numbers::pi);
    }
    b.log_prob[j] = float(logp + (j % 3 == 0 ? (j % 2 ? 0.9 : -0.9) : 0.05 * rng.normal()));
    b.advantages[j] = float(rng.normal());
    b.returns[j] = float(rng.normal());
    b.values[j] = float(v(0, j) + (j % 4 == 0 ? 0.8 : 0.02));
  }
  PpoConfig c;
  c.clip_range = 0.2f;
  c.clip_range_vf = 0.3f;
  c.ent_coef = 0.05f;
  c.vf_coef = 0.7f;
  Eigen::VectorXd ga, gs, gc;
  const PpoLossInfo info = ppoLoss(actor, log_std, critic, b, c, ga, gs, gc);
  EXPECT_GT(info.clip_fraction, 0.2);
  const auto lossAt = [&]() {
    Eigen::VectorXd x, y, z;
    return ppoLoss(actor, log_std, critic, b, c, x, y, z).loss;
  };
  const double h = 1e-6;
  const auto check = [&](Eigen::VectorXd& p, const Eigen::VectorXd& g, const char* what) {
    for (Eigen::Index i = 0; i < p.size(); ++i) {
      const double keep = p[i];
      p[i] = keep + h;
      const double up = lossAt();
      p[i] = keep - h;
      const double down = lossAt();
      p[i] = keep;
      EXPECT_NEAR(g[i], (up - down) / (2 * h), 1e-6 + 1e-4 * std::abs(g[i])) << what << " " << i;
    }
  };
  check(actor.params(), ga, "actor");
  check(log_std, gs, "log_std");
  check(critic.params(), gc, "critic");
}

TEST(PpoLoss, GaussianLogProbIsTheTextbookDensity) {
  Eigen::MatrixXf a(2, 1), mu(2, 1);
  a << 0.5f, -1.0f;
  mu << 0.0f, 0.0f;
  Eigen::VectorXf log_std(2);
  log_std << std::log(0.5f), 0.0f;
  // The density of N(0, 0.5^2) at 0.5 times that of N(0, 1) at -1.
  const double want = std::log(std::exp(-0.5) / (0.5 * std::sqrt(2 * std::numbers::pi))) +
                      std::log(std::exp(-0.5) / std::sqrt(2 * std::numbers::pi));
  EXPECT_NEAR(gaussianLogProb(a, mu, log_std)[0], want, 1e-5);
}

TEST(OrthogonalInit, RowsOrColumnsAreOrthonormalTimesTheGain) {
  Rng rng(2);
  nn::Mlp net(5, nn::mlpLayers({9}, 3, nn::Tanh{}), rng);
  initializeOrthogonal(net, {2.0, 0.5}, rng);
  const auto tensors = net.tensors();
  // Layer 0: 9 x 5 (tall): W^T W = 4 I_5. Layer 1: 3 x 9 (wide): W W^T = 0.25 I_3. Biases 0.
  Eigen::MatrixXf w0 = Eigen::Map<const Eigen::Matrix<float, 9, 5, Eigen::RowMajor>>(
      net.params().data() + tensors[0].offset);
  Eigen::MatrixXf w1 = Eigen::Map<const Eigen::Matrix<float, 3, 9, Eigen::RowMajor>>(
      net.params().data() + tensors[2].offset);
  EXPECT_LT((w0.transpose() * w0 - 4.0f * Eigen::MatrixXf::Identity(5, 5)).norm(), 1e-5f);
  EXPECT_LT((w1 * w1.transpose() - 0.25f * Eigen::MatrixXf::Identity(3, 3)).norm(), 1e-5f);
  EXPECT_EQ(net.params().segment(tensors[1].offset, 9).norm(), 0.0f);
  EXPECT_THROW(initializeOrthogonal(net, {1.0}, rng), InputError);
}

TEST(PpoTrainer, LearnsThePendulumAndRunsIdenticallyOnAnyNumberOfWorkers) {
  // A third of the built-in run: past the untrained policy's -1200, bit-identical on 1 and 2
  // threads, and every rollout whole (12 iterations of 4 x 1024 steps).
  TrainingConfig c = pendulumPpoTrainingConfig();
  c.trainer.steps = 48'000;
  c.trainer.eval_every = 0;
  c.trainer.seed = 21;
  TrainingConfig d = c;
  d.trainer.workers = 2;
  PpoTrainer a(c), b(d);
  const TrainerResult ra = a.run(), rb = b.run();
  EXPECT_EQ(ra.steps, 12 * 4096);
  EXPECT_EQ(ra.updates, 12 * 10 * 64);
  EXPECT_GT(ra.final_eval.mean_return, -800.0);
  EXPECT_EQ(ra.final_eval.returns, rb.final_eval.returns);
  EXPECT_EQ(a.agent().actor().params(), b.agent().actor().params());
  EXPECT_EQ(a.agent().logStd(), b.agent().logStd());
}

TEST(PpoTrainer, ResumeContinuesBitForBit) {
  const auto dir = std::filesystem::temp_directory_path() / "hybridnav_ppo_resume";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  TrainingConfig c = pendulumPpoTrainingConfig();
  c.ppo.steps_per_env = 150;  // episodes of 200 steps: every copy mid-episode at each boundary
  c.ppo.epochs = 2;
  c.ppo.anneal_lr = false;  // the first half below is a shorter run: its decay would differ
  c.trainer.steps = 4 * 150 * 4;
  c.trainer.eval_every = 0;
  c.trainer.eval_episodes = 2;
  PpoTrainer straight(c);
  straight.run();
  TrainingConfig first = c;
  first.trainer.steps = 4 * 150 * 2;
  first.trainer.checkpoint = dir / "run.ckpt";
  PpoTrainer(first).run();
  PpoTrainer resumed(c);
  resumed.resume(dir / "run.ckpt");
  EXPECT_EQ(resumed.step(), 1200);
  resumed.run();
  EXPECT_EQ(straight.agent().actor().params(), resumed.agent().actor().params());
  EXPECT_EQ(straight.agent().critic().params(), resumed.agent().critic().params());
  EXPECT_EQ(straight.episodes(), resumed.episodes());
  TrainingConfig other = c;
  other.ppo.clip_range = 0.3f;
  PpoTrainer refused(other);
  EXPECT_THROW(refused.resume(dir / "run.ckpt"), InputError);
  std::filesystem::remove_all(dir);
}

TEST(PpoConfigFile, ParsesTheBlockAndRefusesMixtures) {
  const TrainingConfig c = parseTrainingConfig(
      "ppo: {actor_hidden: [32], steps_per_env: 128, clip_range: 0.1, activation: relu,\n"
      "      anneal_lr: true}\ntrainer: {steps: 1000, envs: 2}\nenv: {type: pendulum}\n",
      "t.yaml", ".");
  EXPECT_EQ(c.algorithm, Algorithm::Ppo);
  EXPECT_EQ(c.ppo.actor_hidden, std::vector<int>{32});
  EXPECT_EQ(c.ppo.steps_per_env, 128);
  EXPECT_FLOAT_EQ(c.ppo.clip_range, 0.1f);
  EXPECT_EQ(c.ppo.activation, nn::Activation::Relu);
  EXPECT_TRUE(c.ppo.anneal_lr);
  EXPECT_THROW(parseTrainingConfig("td3: {}\nppo: {}\nenv: {type: pendulum}\n", "t.yaml", "."),
               InputError);
  EXPECT_THROW(parseTrainingConfig("ppo: {epochs: 0}\nenv: {type: pendulum}\n", "t.yaml", "."),
               InputError);
  EXPECT_THROW(parseTrainingConfig("algorithm: sac\nenv: {type: pendulum}\n", "t.yaml", "."),
               InputError);
}

TEST(PpoConfigFile, TheShippedPendulumConfigIsTheBuiltInOne) {
  const auto path = std::filesystem::path(HYBRIDNAV_SOURCE_DIR) / "data/configs/pendulum_ppo.yaml";
  const TrainingConfig file = loadTrainingConfig(path);
  const TrainingConfig built = pendulumPpoTrainingConfig();
  EXPECT_EQ(ppoConfigJson(file.ppo), ppoConfigJson(built.ppo));
  EXPECT_EQ(file.trainer.envs, built.trainer.envs);
  EXPECT_EQ(file.trainer.steps, built.trainer.steps);
  EXPECT_EQ(file.trainer.eval_episodes, built.trainer.eval_episodes);
}
