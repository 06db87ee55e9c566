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
#include "test_support.hpp"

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

TEST(RolloutQueue, TakesTheNamedWorkersSegmentWhateverArrivedFirst) {
  RolloutQueue q;
  EXPECT_TRUE(q.push(segment(3)));
  EXPECT_TRUE(q.push(segment(3)));
  std::thread producer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    q.push(segment(1));
  });
  const std::optional<RolloutSegment> first = q.take(1);  // waits for the producer
  producer.join();
  ASSERT_TRUE(first);
  EXPECT_EQ(first->worker, 1);
  EXPECT_EQ(q.size(), 2u);
  EXPECT_EQ(q.take(3)->worker, 3);
  EXPECT_EQ(q.size(), 1u);
}

TEST(AppoSchedule, TakesWorkersInRotationFromWhereThePreviousUpdateStopped) {
  // 4 workers, 3 segments per update: 0 1 2 | 3 0 1 | 2 3 0 | 1 2 3 | 0 1 2 ...
  EXPECT_EQ(appoSchedule(0, 3, 4), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(appoSchedule(1, 3, 4), (std::vector<int>{3, 0, 1}));
  EXPECT_EQ(appoSchedule(2, 3, 4), (std::vector<int>{2, 3, 0}));
  EXPECT_EQ(appoSchedule(3, 3, 4), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(appoSchedule(4, 3, 4), (std::vector<int>{0, 1, 2}));
  // One per worker: synchronous, every worker in order.
  EXPECT_EQ(appoSchedule(7, 4, 4), (std::vector<int>{0, 1, 2, 3}));
}

TEST(RolloutQueue, CloseWakesAWaitingLearnerAndRefusesLaterPushes) {
  RolloutQueue q;
  std::atomic<bool> returned{false};
  std::thread learner([&] {
    EXPECT_FALSE(q.take(5).has_value());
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
  // 80 segments of 1024 steps, two per update in rotation, where an untrained policy scores
  // about -1200 over 10 episodes.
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

TEST(AppoTrainer, ARunIsBitExactOnAQuietAndOnABusyMachine) {
  // Four workers, three segments per update (so segments are up to a version stale), and one
  // evaluation: the second run has two threads spinning beside it, which changes which worker
  // finishes first but not what the learner reads.
  TrainingConfig c = appoConfig(16 * 256, 4, 3);
  AppoTrainer quiet(c);
  const TrainerResult a = quiet.run();
  TrainerResult b;
  AppoTrainer busy(c);
  {
    hybridnav::test::BusyLoad load(2);
    b = busy.run();
  }
  EXPECT_EQ(quiet.version(), busy.version());
  EXPECT_EQ(quiet.step(), busy.step());
  EXPECT_TRUE(quiet.agent().actor().params() == busy.agent().actor().params());
  EXPECT_TRUE(quiet.agent().critic().params() == busy.agent().critic().params());
  EXPECT_EQ(a.final_eval.mean_return, b.final_eval.mean_return);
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
