#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/envs/pendulum.hpp"
#include "hybridnav/learning/policy.hpp"
#include "hybridnav/learning/training/td3_trainer.hpp"
#include "hybridnav/learning/training/train_config.hpp"
#include "hybridnav/learning/training/train_loop.hpp"
#include "hybridnav/nn/safetensors.hpp"

using namespace hybridnav::learning;
namespace nn = hybridnav::nn;
using hybridnav::core::InputError;

namespace {

/// Pendulum with small networks: fast, and every code path (warm-up, decaying exploration,
/// several updates per round, a wrapping replay ring) within a few hundred steps.
TrainingConfig tinyConfig(std::int64_t steps) {
  TrainingConfig c;
  c.td3 = pendulumZooConfig();
  c.td3.actor_hidden = {16};
  c.td3.critic_hidden = {16, 8};
  c.td3.batch_size = 32;
  c.td3.buffer_size = 250;
  c.td3.warmup_steps = 100;
  c.td3.train_freq = 2;
  c.td3.gradient_steps = 3;
  c.td3.exploration_noise = 0.5f;
  c.td3.exploration_noise_final = 0.1f;
  c.td3.exploration_decay_steps = 500;
  c.trainer.steps = steps;
  c.trainer.eval_every = 200;
  c.trainer.eval_episodes = 2;
  c.trainer.log_every = 50;
  c.trainer.stats_window = 3;
  c.trainer.seed = 11;
  c.env_yaml = "type: pendulum";
  return c;
}

class TrainerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("hybridnav_trainer_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path path(const std::string& name) const { return dir_ / name; }
  std::filesystem::path dir_;
};

bool sameBits(const Eigen::VectorXf& a, const Eigen::VectorXf& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(float) * static_cast<std::size_t>(a.size())) == 0;
}

void expectSameState(const Td3Trainer& a, const Td3Trainer& b) {
  const Td3Agent& x = a.agent();
  const Td3Agent& y = b.agent();
  EXPECT_TRUE(sameBits(x.actor().params(), y.actor().params()));
  EXPECT_TRUE(sameBits(x.actorTarget().params(), y.actorTarget().params()));
  for (int k = 0; k < x.numCritics(); ++k) {
    EXPECT_TRUE(sameBits(x.critic(k).params(), y.critic(k).params())) << k;
    EXPECT_TRUE(sameBits(x.criticTarget(k).params(), y.criticTarget(k).params())) << k;
    EXPECT_TRUE(sameBits(x.criticOptimizer(k).secondMoment(), y.criticOptimizer(k).secondMoment()));
  }
  EXPECT_TRUE(sameBits(x.actorOptimizer().firstMoment(), y.actorOptimizer().firstMoment()));
  EXPECT_EQ(x.actorOptimizer().steps(), y.actorOptimizer().steps());
  EXPECT_EQ(x.updates(), y.updates());
  EXPECT_EQ(a.step(), b.step());
  EXPECT_EQ(a.episodes(), b.episodes());
  EXPECT_EQ(a.buffer().position(), b.buffer().position());
  ASSERT_EQ(a.buffer().size(), b.buffer().size());
  const Eigen::Index n = a.buffer().size();  // slots past size() hold no transition
  EXPECT_TRUE((a.buffer().observations().leftCols(n).array() ==
               b.buffer().observations().leftCols(n).array())
                  .all());
  EXPECT_TRUE(
      (a.buffer().actions().leftCols(n).array() == b.buffer().actions().leftCols(n).array()).all());
  EXPECT_TRUE((a.buffer().rewards().head(n).array() == b.buffer().rewards().head(n).array()).all());
}

/// Rows of a CSV file (header included).
std::vector<std::string> lines(const std::filesystem::path& p) {
  std::istringstream in(hybridnav::core::readFile(p));
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

/// A 1-D environment whose episodes (20 steps) depend on the seed and on how many episodes
/// began before: that count is its persistent state.
class CountingEnv : public Environment {
 public:
  int observationDim() const override { return 2; }
  int actionDim() const override { return 1; }
  Eigen::VectorXf reset(std::uint64_t seed) override {
    ++started_;
    seeds.push_back(seed);
    t_ = 0;
    x_ = static_cast<float>(seed % 1000) * 1e-3f;
    return Eigen::Vector2f(x_, static_cast<float>(started_ % 7));
  }
  StepResult step(const Eigen::Ref<const Eigen::VectorXf>& action) override {
    x_ += 0.1f * action[0];
    ++t_;
    StepResult s;
    s.obs = Eigen::Vector2f(x_, static_cast<float>(started_ % 7));
    s.reward = -std::abs(x_);
    s.success = std::abs(x_) > 0.9f;
    s.terminated = s.success;
    s.truncated = !s.terminated && t_ >= 20;
    return s;
  }
  std::string persistentState() const override { return std::to_string(started_); }
  void restorePersistentState(const std::string& state) override { started_ = std::stoi(state); }

  std::vector<std::uint64_t> seeds;

 private:
  int started_ = 0;
  int t_ = 0;
  float x_ = 0.0f;
};

/// Like CountingEnv but without declaring its persistent state: not replayable.
class ForgetfulEnv : public CountingEnv {
 public:
  std::string persistentState() const override { return {}; }
  void restorePersistentState(const std::string&) override {}
};

template <class Env>
EnvironmentHandle handle(Env** train = nullptr, Env** eval = nullptr) {
  EnvironmentHandle h;
  auto t = std::make_unique<Env>();
  auto e = std::make_unique<Env>();
  if (train) *train = t.get();
  if (eval) *eval = e.get();
  h.train = std::move(t);
  h.eval = std::move(e);
  h.spec_json = R"({"env":"counting","observation_dim":2,"action_dim":1})";
  return h;
}

}  // namespace

TEST_F(TrainerTest, ResumeFromAMidEpisodeCheckpointContinuesBitForBit) {
  // 300 = one and a half pendulum episodes; the replay ring (250) has wrapped by then.
  Td3Trainer straight(tinyConfig(600));
  const TrainerResult a = straight.run();

  TrainingConfig first_half = tinyConfig(300);
  first_half.trainer.checkpoint = path("run.ckpt");
  Td3Trainer before(first_half);
  before.run();
  EXPECT_EQ(before.buffer().size(), 250);
  EXPECT_NE(before.buffer().position(), 0);

  Td3Trainer resumed(tinyConfig(600));
  resumed.resume(path("run.ckpt"));
  EXPECT_EQ(resumed.step(), 300);
  const TrainerResult b = resumed.run();

  expectSameState(straight, resumed);
  EXPECT_EQ(a.final_eval.returns, b.final_eval.returns);
  EXPECT_EQ(a.steps, 600);
  EXPECT_EQ(b.steps, 600);
  EXPECT_EQ(a.updates, b.updates);
  EXPECT_EQ(a.updates, 3 * (600 - 100) / 2);
}

TEST_F(TrainerTest, ResumeRestoresPersistentEnvironmentStateAndRefusesAForgetfulOne) {
  TrainingConfig c = tinyConfig(130);
  c.td3.warmup_steps = 30;
  c.td3.buffer_size = 1000;
  Td3Trainer straight(c, handle<CountingEnv>());
  straight.run();

  c.trainer.steps = 65;  // mid-episode
  c.trainer.checkpoint = path("count.ckpt");
  Td3Trainer(c, handle<CountingEnv>()).run();
  c.trainer.steps = 130;
  c.trainer.checkpoint.clear();
  Td3Trainer resumed(c, handle<CountingEnv>());
  resumed.resume(path("count.ckpt"));
  resumed.run();
  expectSameState(straight, resumed);

  c.trainer.steps = 65;
  c.trainer.checkpoint = path("forgetful.ckpt");
  Td3Trainer(c, handle<ForgetfulEnv>()).run();
  c.trainer.steps = 130;
  Td3Trainer broken(c, handle<ForgetfulEnv>());
  try {
    broken.resume(path("forgetful.ckpt"));
    FAIL() << "resumed a non-repeatable environment";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("replaying the current episode"), std::string::npos)
        << e.what();
  }
}

TEST_F(TrainerTest, ResumeRefusesAnotherConfigurationOrEnvironment) {
  TrainingConfig c = tinyConfig(120);
  c.trainer.checkpoint = path("run.ckpt");
  Td3Trainer(c).run();

  TrainingConfig other = tinyConfig(200);
  other.td3.gamma = 0.5f;
  Td3Trainer t(other);
  try {
    t.resume(path("run.ckpt"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              path("run.ckpt").string() +
                  ": written for a different td3 configuration: td3.gamma is 0.98 in the "
                  "checkpoint, 0.5 in the config");
  }
  TrainingConfig counting = tinyConfig(200);
  Td3Trainer u(counting, [] {
    EnvironmentHandle h;
    h.train = std::make_unique<PendulumEnv>();
    h.eval = std::make_unique<PendulumEnv>();
    h.spec_json = R"({"env":"pendulum","observation_dim":3,"action_dim":1,"variant":2})";
    return h;
  }());
  EXPECT_THROW(u.resume(path("run.ckpt")), InputError);
  Td3Trainer v(tinyConfig(200));
  savePolicy(path("p.safetensors"), v.agent(), v.specJson(), "{}");
  EXPECT_THROW(v.resume(path("p.safetensors")), InputError);  // a policy is not a checkpoint
}

TEST_F(TrainerTest, TrainingAndEvaluationSeedsAreDisjoint) {
  TrainingConfig c = tinyConfig(400);
  c.trainer.eval_every = 100;
  c.trainer.eval_episodes = 3;
  CountingEnv *train = nullptr, *eval = nullptr;
  Td3Trainer t(c, handle<CountingEnv>(&train, &eval));
  t.run();
  ASSERT_GE(train->seeds.size(), 20u);
  for (std::uint64_t s : train->seeds) EXPECT_LT(s, kFirstHeldOutSeed);
  ASSERT_EQ(eval->seeds.size(), 4u * 3u);  // evaluations at 100, 200, 300, 400
  for (std::size_t i = 0; i < eval->seeds.size(); ++i)
    EXPECT_EQ(eval->seeds[i], kFirstHeldOutSeed + i % 3);
}

TEST_F(TrainerTest, SameSeedSameRunOtherSeedOtherRun) {
  Td3Trainer a(tinyConfig(250)), b(tinyConfig(250));
  TrainingConfig other = tinyConfig(250);
  other.trainer.seed = 12;
  Td3Trainer c(other);
  a.run();
  b.run();
  c.run();
  expectSameState(a, b);
  EXPECT_FALSE(sameBits(a.agent().actor().params(), c.agent().actor().params()));
}

TEST_F(TrainerTest, CsvLogAndProgressReports) {
  TrainingConfig c = tinyConfig(420);
  c.trainer.log = path("log.csv");
  std::vector<TrainerStatus> reports;
  Td3Trainer t(c);
  t.run([&](const TrainerStatus& s) { reports.push_back(s); });

  const std::vector<std::string> rows = lines(path("log.csv"));
  EXPECT_EQ(rows.at(0),
            "step,episode_return,success_rate,collision_rate,timeout_rate,mean_q,actor_loss,"
            "critic_loss,steps_per_s,eval_return,eval_success");
  // Rows every 50 steps, plus the final step 420 (with the final evaluation).
  ASSERT_EQ(rows.size(), 1u + 8u + 1u);
  ASSERT_EQ(reports.size(), 9u);
  EXPECT_EQ(rows[1].substr(0, 4), "50,,");  // no finished episode, no update yet
  EXPECT_EQ(rows.back().substr(0, 4), "420,");
  for (std::size_t i = 0; i < reports.size(); ++i) {
    const TrainerStatus& s = reports[i];
    EXPECT_EQ(s.step, i < 8 ? 50 * std::int64_t(i + 1) : 420);
    EXPECT_EQ(s.total_steps, 420);
    EXPECT_EQ(s.evaluation.has_value(), s.step % 200 == 0 || s.step == 420) << s.step;
    EXPECT_EQ(s.episodes, s.step / 200);
    if (s.episodes > 0) {
      ASSERT_TRUE(s.mean_return.has_value());
      EXPECT_EQ(s.timeout_rate, 1.0);  // Pendulum only ends by its time limit
      EXPECT_EQ(s.success_rate, 0.0);
    }
    EXPECT_EQ(s.mean_q.has_value(), s.step > 100);
    EXPECT_GT(s.steps_per_s, 0.0);
  }
  // The row columns follow the report: 11 cells, evaluation cells only where evaluated.
  for (std::size_t i = 1; i < rows.size(); ++i) {
    std::vector<std::string> cells;
    std::stringstream ss(rows[i] + ",");
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 11u) << rows[i];
    EXPECT_EQ(!cells[9].empty(), reports[i - 1].evaluation.has_value()) << rows[i];
  }
  const TrainerStatus& last = reports.back();
  ASSERT_TRUE(last.evaluation);
  EXPECT_EQ(last.evaluation->episodes, 2);
  EXPECT_EQ(last.evaluation->mean_length, 200.0);
  EXPECT_EQ(last.evaluation->timeout_rate, 1.0);
}

TEST_F(TrainerTest, ResumedLogKeepsTheRowsUpToTheCheckpoint) {
  TrainingConfig c = tinyConfig(300);
  c.trainer.log = path("log.csv");
  c.trainer.checkpoint = path("run.ckpt");
  c.trainer.checkpoint_every = 150;
  Td3Trainer(c).run();  // rows up to 300; the last checkpoint is at 300
  std::vector<std::string> rows = lines(path("log.csv"));
  ASSERT_EQ(rows.size(), 1u + 6u);

  // Resume from a copy of the 150-step checkpoint: run a fresh 150-step run to get it.
  TrainingConfig half = c;
  half.trainer.steps = 150;
  half.trainer.log = path("half.csv");
  half.trainer.checkpoint = path("half.ckpt");
  Td3Trainer(half).run();
  TrainingConfig rest = c;
  rest.trainer.steps = 400;
  rest.trainer.checkpoint.clear();
  Td3Trainer t(rest);
  t.resume(path("half.ckpt"));
  t.run();
  rows = lines(path("log.csv"));
  std::vector<std::int64_t> steps;
  for (std::size_t i = 1; i < rows.size(); ++i) steps.push_back(std::stoll(rows[i]));
  EXPECT_EQ(steps, (std::vector<std::int64_t>{50, 100, 150, 200, 250, 300, 350, 400}));
}

TEST_F(TrainerTest, ResumingAFinishedRunAddsNoRow) {
  TrainingConfig c = tinyConfig(220);
  c.trainer.log = path("log.csv");
  c.trainer.checkpoint = path("run.ckpt");
  Td3Trainer(c).run();
  const std::vector<std::string> finished = lines(path("log.csv"));
  ASSERT_EQ(finished.size(), 1u + 4u + 1u);  // 50, 100, 150, 200, then the final 220
  ASSERT_EQ(finished.back().substr(0, 4), "220,");

  for (int again = 0; again < 2; ++again) {
    Td3Trainer t(c);
    t.resume(path("run.ckpt"));
    std::vector<TrainerStatus> reports;
    const TrainerResult r = t.run([&](const TrainerStatus& s) { reports.push_back(s); });
    EXPECT_EQ(r.steps, 220);
    ASSERT_EQ(reports.size(), 1u);  // the final evaluation is still reported
    EXPECT_EQ(reports[0].step, 220);
    EXPECT_EQ(lines(path("log.csv")), finished);
  }
}

TEST_F(TrainerTest, ResumedLogDropsARowCutOffByAKill) {
  TrainingConfig c = tinyConfig(150);
  c.trainer.log = path("log.csv");
  c.trainer.checkpoint = path("run.ckpt");
  c.trainer.checkpoint_every = 100;
  TrainingConfig half = c;
  half.trainer.steps = 100;
  Td3Trainer(half).run();
  // A killed writer left the start of a row: "10" would read as step 10 <= 100.
  std::string text = hybridnav::core::readFile(path("log.csv"));
  ASSERT_EQ(lines(path("log.csv")).size(), 1u + 2u);
  std::ofstream(path("log.csv"), std::ios::app) << "10";
  Td3Trainer t(c);
  t.resume(path("run.ckpt"));
  t.run();
  std::vector<std::int64_t> steps;
  const std::vector<std::string> rows = lines(path("log.csv"));
  for (std::size_t i = 1; i < rows.size(); ++i) steps.push_back(std::stoll(rows[i]));
  EXPECT_EQ(steps, (std::vector<std::int64_t>{50, 100, 150}));
  EXPECT_EQ(hybridnav::core::readFile(path("log.csv")).substr(0, text.size()), text);
}

TEST_F(TrainerTest, StaleTemporariesOfCheckpointAndLogGoAtTheStart) {
  TrainingConfig c = tinyConfig(60);
  c.trainer.log = path("log.csv");
  c.trainer.checkpoint = path("run.ckpt");
  const std::string stale = ".tmp4294967296";  // beyond any process id: its writer is gone
  for (const char* name : {".run.ckpt", ".log.csv", ".other.ckpt"})
    std::ofstream(path(std::string(name) + stale)) << "partial";
  Td3Trainer t(c);
  bool checked = false;
  t.run([&](const TrainerStatus&) {
    if (checked) return;
    checked = true;  // at the first report, long before the checkpoint is written
    EXPECT_FALSE(std::filesystem::exists(path(".run.ckpt" + stale)));
    EXPECT_FALSE(std::filesystem::exists(path(".log.csv" + stale)));
  });
  EXPECT_TRUE(checked);
  EXPECT_TRUE(std::filesystem::exists(path(".other.ckpt" + stale)));  // not ours to remove
}

TEST_F(TrainerTest, InitFineTunesFromAPolicyWithTheActorFrozenFirst) {
  Td3Trainer source(tinyConfig(300));
  source.run();
  source.savePolicy(path("p.safetensors"));
  source.saveCheckpoint(path("p.ckpt"));
  const Eigen::VectorXf actor = source.agent().actor().params();

  TrainingConfig c = tinyConfig(160);  // updates: 3 * (160 - 100) / 2 = 90
  c.trainer.seed = 99;
  c.trainer.actor_freeze_updates = 90;
  Td3Trainer frozen(c);
  frozen.init(path("p.safetensors"));
  EXPECT_TRUE(sameBits(frozen.agent().actor().params(), actor));
  EXPECT_TRUE(sameBits(frozen.agent().actorTarget().params(), actor));
  EXPECT_FALSE(sameBits(frozen.agent().critic(0).params(), source.agent().critic(0).params()));
  frozen.run();
  EXPECT_EQ(frozen.agent().updates(), 90);
  EXPECT_TRUE(sameBits(frozen.agent().actor().params(), actor));  // only critics learned
  EXPECT_EQ(frozen.agent().actorOptimizer().steps(), 0);          // reset when the freeze ends

  c.trainer.actor_freeze_updates = 30;
  Td3Trainer tuned(c);
  tuned.init(path("p.ckpt"));  // a checkpoint also gives the critics
  EXPECT_TRUE(sameBits(tuned.agent().critic(1).params(), source.agent().critic(1).params()));
  EXPECT_TRUE(
      sameBits(tuned.agent().criticTarget(0).params(), source.agent().criticTarget(0).params()));
  tuned.run();
  EXPECT_FALSE(sameBits(tuned.agent().actor().params(), actor));
  EXPECT_EQ(tuned.agent().actorOptimizer().steps(), (90 - 30) / 2);
}

TEST_F(TrainerTest, InitRefusesAnotherSpecOrArchitecture) {
  Td3Trainer source(tinyConfig(120));
  source.savePolicy(path("p.safetensors"));
  TrainingConfig wider = tinyConfig(120);
  wider.td3.actor_hidden = {32};
  Td3Trainer w(wider);
  try {
    w.init(path("p.safetensors"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("architecture.layers[0].out_features is 16 in the file, "
                                         "32 in the config"),
              std::string::npos)
        << e.what();
  }
  savePolicy(path("q.safetensors"), source.agent(),
             R"({"env":"pendulum","observation_dim":3,"action_dim":2})", "{}");
  Td3Trainer t(tinyConfig(120));
  try {
    t.init(path("q.safetensors"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("spec field 'action_dim' is 2 in the policy, 1 in the "
                                         "environment"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(TrainerTest, CheckpointsAreSafetensorsWithTheWholeState) {
  TrainingConfig c = tinyConfig(240);
  c.trainer.checkpoint = path("run.ckpt");
  c.trainer.checkpoint_every = 120;
  Td3Trainer t(c);
  t.run();
  const nn::SafeTensors st = nn::SafeTensors::load(path("run.ckpt"));
  EXPECT_EQ(st.requireMetadata("kind"), "checkpoint");
  EXPECT_EQ(st.read<std::int64_t>("trainer.step", {})[0], 240);
  EXPECT_EQ(st.read<std::int64_t>("agent.updates", {})[0], t.agent().updates());
  EXPECT_EQ(st.require("buffer.obs").shape, (std::vector<std::int64_t>{240, 3}));
  EXPECT_EQ(st.require("critic1_target.0.weight").shape, (std::vector<std::int64_t>{16, 4}));
  EXPECT_EQ(st.read<std::int64_t>("adam.critic0.step", {})[0], t.agent().updates());
  EXPECT_EQ(st.require("trainer.episode_actions").shape, (std::vector<std::int64_t>{40, 1}));
  // Its actor is a policy too.
  LoadedPolicy p = loadPolicy(path("run.ckpt"));
  EXPECT_TRUE(sameBits(p.actor.params(), t.agent().actor().params()));
}

TEST(TrainerSmoke, LearnsToSwingThePendulumUp) {
  // An untrained policy scores about -1200 on Pendulum-v1, a swing-up policy about -150.
  TrainingConfig c;
  c.td3 = pendulumZooConfig();
  c.td3.actor_hidden = {128, 128};
  c.td3.critic_hidden = {128, 128};
  c.td3.warmup_steps = 1000;
  c.td3.batch_size = 128;
  c.td3.train_freq = 1;
  c.td3.gradient_steps = 1;
  c.trainer.steps = 8000;
  c.trainer.eval_every = 0;
  c.trainer.eval_episodes = 10;
  c.trainer.seed = 1;
  const TrainerResult r = Td3Trainer(c).run();
  EXPECT_GT(r.final_eval.mean_return, -400.0);
  EXPECT_EQ(r.updates, 7000);
  EXPECT_EQ(r.episodes, 40);
}
