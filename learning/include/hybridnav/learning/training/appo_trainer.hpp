#pragma once

#include <Eigen/Core>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <vector>

#include "hybridnav/learning/algorithms/ppo.hpp"
#include "hybridnav/learning/buffers/episode_slots.hpp"
#include "hybridnav/learning/envs/env_registry.hpp"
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

/// \brief The global queue between rollout workers and the learner.
///
/// Workers push; the learner waits for at least n segments and takes all that are there.
/// close() wakes every waiter: a closed queue takes no more segments and its waiters return.
class RolloutQueue {
 public:
  /// \brief Adds a segment; false when the queue is closed (the segment is dropped).
  bool push(RolloutSegment segment);
  /// \brief Waits until at least n segments are queued (or the queue closes), then takes
  /// them all, in arrival order; empty once closed.
  std::vector<RolloutSegment> takeAtLeast(std::size_t n);
  void close();
  bool closed() const;
  std::size_t size() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<RolloutSegment> segments_;
  bool closed_ = false;
};

/// \brief Asynchronous PPO with a worker per task, as in the laser-navigation study: each of
/// trainer.envs workers owns an environment copy held to task w % tasks (when the environment
/// has tasks), collects ppo.steps_per_env steps with its copy of the latest policy, computes
/// GAE, pushes the segment to the global queue and waits to be notified of a new policy. The
/// learner trains (ppo.epochs of minibatches) once appo.min_segments segments are queued, on all
/// queued segments, then publishes the new parameters and notifies the workers.
///
/// Workers run free on their own threads, so a run is not bit-exact (segments meet the learner
/// in arrival order). A checkpoint holds the networks, optimiser states and counters; resume()
/// continues from them with fresh episodes.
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
  void learn(std::vector<RolloutSegment>& segments);
  void publish();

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
  double log_policy_ = 0.0, log_value_ = 0.0, log_entropy_ = 0.0, log_kl_ = 0.0, log_clip_ = 0.0;
  std::int64_t log_updates_ = 0;
};

}  // namespace hybridnav::learning
