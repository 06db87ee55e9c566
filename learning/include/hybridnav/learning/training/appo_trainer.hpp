#pragma once

#include <Eigen/Core>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "hybridnav/learning/algorithms/ppo.hpp"
#include "hybridnav/learning/envs/env_registry.hpp"
#include "hybridnav/learning/training/episode_slots.hpp"
#include "hybridnav/learning/training/td3_trainer.hpp"

namespace hybridnav::learning {

/// \brief One worker's rollout segment: what it collected with policy version `version`, its
/// advantages and value targets computed on the worker (GAE with the worker's value network).
struct RolloutSegment {
  int worker = 0;
  std::int64_t version = 0;
  Eigen::MatrixXf obs, actions;
  Eigen::RowVectorXf log_prob, values, advantages, returns;
  std::vector<FinishedEpisode> finished;  ///< episodes that ended in the segment
  std::vector<int> finished_tasks;        ///< the task of each (-1 without tasks)
};

/// \brief The queue between rollout workers and the learner, one line per worker.
///
/// Workers push; the learner takes the next segment of the worker it names, waiting for it, so
/// that what it learns from never depends on which thread finished first. close() wakes every
/// waiter: a closed queue takes no more segments and its waiters return.
class RolloutQueue {
 public:
  /// \brief Adds a segment to its worker's line; false when the queue is closed (the segment
  /// is dropped).
  bool push(RolloutSegment segment);
  /// \brief Waits for the oldest segment of `worker` (or for the queue to close) and takes it;
  /// nullopt once closed.
  std::optional<RolloutSegment> take(int worker);
  void close();
  bool closed() const;
  /// \brief Segments queued, over every worker.
  std::size_t size() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::map<int, std::deque<RolloutSegment>> lines_;
  bool closed_ = false;
};

/// \brief The workers whose segments update `update` of asynchronous PPO learns from, in the
/// order it reads them: `per_update` workers of `workers` in rotation, starting where the
/// previous update stopped ((update * per_update + i) mod workers).
std::vector<int> appoSchedule(std::int64_t update, int per_update, int workers);

/// \brief Asynchronous PPO with a worker per task, as in the laser-navigation study: each of
/// trainer.envs workers owns an environment copy held to task w % tasks (when the environment
/// has tasks), collects ppo.steps_per_env steps with its copy of the latest policy, computes
/// GAE, pushes the segment to the queue and waits for the policy it is to collect with next.
/// Each update learns (ppo.epochs of minibatches) from appo.min_segments segments (0: one per
/// worker) of the workers appoSchedule() names, in that order; those workers then collect their
/// next segment with the update's policy while the others still collect with older ones. How
/// stale a segment is thus follows from the schedule, not from thread timing: a run is bit-exact
/// for a seed on a quiet or a busy machine. A checkpoint holds the networks, optimiser states and
/// counters; resume() continues from them with fresh episodes.
class AppoTrainer final : public TrainingRun {
 public:
  explicit AppoTrainer(const TrainingConfig& config);
  AppoTrainer(const TrainingConfig& config, EnvironmentHandle env);
  ~AppoTrainer() override;

  void init(const std::filesystem::path& policy_or_checkpoint) override;
  void resume(const std::filesystem::path& checkpoint) override;
  TrainerResult run(const ProgressCallback& progress = {}) override;
  void saveCheckpoint(const std::filesystem::path& path) const override;
  void savePolicy(const std::filesystem::path& path) const override;

  const PpoAgent& agent() const { return agent_; }
  std::int64_t step() const { return step_; }
  std::int64_t episodes() const { return episodes_; }
  /// \brief Policy versions published so far (one per update).
  std::int64_t version() const { return version_; }
  /// \brief Success rate of the finished training episodes per task (over the stats window).
  std::vector<double> taskSuccess() const;

 private:
  struct Worker;
  struct Shared;

  void startWorkers();
  void stopWorkers();
  /// One update: the scheduled segments taken, counted and learned from, their workers
  /// handed the new policy.
  void iterate(int per_update);
  void learn(std::vector<RolloutSegment>& segments);
  /// Hands the current policy (version_) to `workers` for their next segment.
  void release(const std::vector<int>& workers);

  TrainingConfig config_;
  EnvironmentHandle env_;
  PpoAgent agent_;
  core::Rng worker_seeds_;
  std::vector<std::unique_ptr<Environment>> envs_;
  std::unique_ptr<Shared> shared_;
  std::vector<std::unique_ptr<Worker>> workers_;
  EpisodeWindow window_;
  std::vector<std::deque<std::uint8_t>> task_outcomes_;
  std::int64_t step_ = 0;
  std::int64_t episodes_ = 0;
  std::int64_t version_ = 0;
  PpoLossSums log_sums_;
};

}  // namespace hybridnav::learning
