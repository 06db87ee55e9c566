// Asynchronous PPO: the rollout queue, worker start and shutdown, errors from a worker, and
// learning on per-task workers.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/envs/pendulum.hpp"
#include "hybridnav/learning/training/appo_trainer.hpp"
#include "hybridnav/learning/training/train_config.hpp"

using namespace hybridnav::learning;
using hybridnav::core::InputError;

namespace {

RolloutSegment segment(int worker) {
  RolloutSegment s;
  s.worker = worker;
  s.obs = Eigen::MatrixXf::Constant(1, 2, float(worker));
  return s;
}

TrainingConfig appoConfig(std::int64_t steps, int workers, int min_segments) {
  TrainingConfig c = pendulumPpoTrainingConfig();
  c.algorithm = Algorithm::Appo;
  c.ppo.steps_per_env = 256;
  c.trainer.steps = steps;
  c.trainer.envs = workers;
  c.trainer.eval_every = 0;
  c.trainer.eval_episodes = 4;
  c.appo.min_segments = min_segments;
  return c;
}

/// Pendulum that throws on its n-th step.
class BrokenPendulum : public PendulumEnv {
 public:
  explicit BrokenPendulum(int fail_at) : fail_at_(fail_at) {}
  StepResult step(const Eigen::Ref<const Eigen::VectorXf>& action) override {
    if (++steps_ == fail_at_) throw InputError("sensor cable cut");
    return PendulumEnv::step(action);
  }

 private:
  int fail_at_;
  int steps_ = 0;
};

}  // namespace

TEST(RolloutQueue, TakesEverythingOnceEnoughArrivedInArrivalOrder) {
  RolloutQueue q;
  EXPECT_TRUE(q.push(segment(3)));
  std::thread producer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    q.push(segment(1));
    q.push(segment(2));
  });
  const std::vector<RolloutSegment> got = q.takeAtLeast(3);  // waits for the producer
  producer.join();
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].worker, 3);
  EXPECT_EQ(got[1].worker, 1);
  EXPECT_EQ(got[2].worker, 2);
  EXPECT_EQ(q.size(), 0u);
}

TEST(RolloutQueue, CloseWakesAWaitingLearnerAndRefusesLaterPushes) {
  RolloutQueue q;
  std::atomic<bool> returned{false};
  std::thread learner([&] {
    EXPECT_TRUE(q.takeAtLeast(5).empty());
    returned = true;
  });
  q.push(segment(0));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_FALSE(returned.load());
  q.close();
  learner.join();
  EXPECT_TRUE(returned.load());
  EXPECT_TRUE(q.closed());
  EXPECT_FALSE(q.push(segment(1)));
}

TEST(AppoTrainer, FourWorkersLearnThePendulumAndShutDownAtTheEnd) {
  // 80 segments of 1024 steps; in 8 runs of this test: -197 to -349 over 10 episodes, where
  // an untrained policy scores about -1200 (the workers run free: not bit-exact).
  TrainingConfig c = appoConfig(81'920, 4, 2);
  c.trainer.eval_episodes = 10;
  AppoTrainer t(c);
  const TrainerResult r = t.run();
  EXPECT_GE(r.steps, 81'920);
  EXPECT_GT(t.version(), 0);
  EXPECT_GT(r.final_eval.mean_return, -700.0);
  // run() returned: every worker thread has been joined (a second run continues cleanly).
  AppoTrainer u(appoConfig(8'192, 4, 2));
  u.run();
  EXPECT_GE(u.step(), 8'192);
}

TEST(AppoTrainer, AWorkersErrorReachesTheLearnerAndStopsTheOthers) {
  TrainingConfig c = appoConfig(100'000, 3, 0);
  EnvironmentHandle h;
  h.train = std::make_unique<BrokenPendulum>(1000);
  h.eval = std::make_unique<PendulumEnv>();
  h.make_train = [] { return std::make_unique<PendulumEnv>(); };
  h.spec_json = R"({"env":"pendulum","observation_dim":3,"action_dim":1})";
  AppoTrainer t(c, std::move(h));
  try {
    t.run();
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "sensor cable cut");
  }
  EXPECT_LT(t.step(), 100'000);
}

TEST(AppoTrainer, RefusesAMinimumBatchLargerThanTheWorkers) {
  EXPECT_THROW(AppoTrainer(appoConfig(1000, 2, 3)), InputError);
  TrainingConfig ppo = appoConfig(1000, 2, 0);
  ppo.algorithm = Algorithm::Ppo;
  EXPECT_THROW(AppoTrainer{ppo}, InputError);
}
