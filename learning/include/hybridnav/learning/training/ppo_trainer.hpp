#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "hybridnav/learning/algorithms/ppo.hpp"
#include "hybridnav/learning/buffers/rollouts.hpp"
#include "hybridnav/learning/envs/env_registry.hpp"
#include "hybridnav/learning/training/episode_slots.hpp"
#include "hybridnav/learning/training/td3_trainer.hpp"
#include "hybridnav/nn/worker_pool.hpp"

namespace hybridnav::learning {

/// \brief PPO training (the `ppo:` block of a training config) on trainer.envs environment
/// copies stepped in lock-step.
///
/// Each iteration collects ppo.steps_per_env rounds from every copy (one batched forward per
/// round, noise drawn in copy order), bootstraps episodes cut by a time limit with the value of
/// their final observation, computes GAE(lambda), then runs ppo.epochs passes of shuffled
/// minibatches, as Stable-Baselines3 does; a run ends after the iteration that reaches
/// trainer.steps, so the step count is rounded up to whole rollouts. trainer.workers threads step
/// the copies; the result is bit-identical for any number of them. Evaluations, CSV rows and
/// checkpoints fall at the end of the iteration in which their period is reached; a checkpoint
/// holds the networks, log std, Adam states, generators, counters and every copy's current
/// episode, so resume() continues exactly. CSV columns: step, episode_return, success_rate,
/// collision_rate, timeout_rate, mean_value, policy_loss, value_loss, entropy, approx_kl,
/// clip_fraction, steps_per_s, eval_return, eval_success.
class PpoTrainer final : public TrainingRun {
 public:
  explicit PpoTrainer(const TrainingConfig& config);
  PpoTrainer(const TrainingConfig& config, EnvironmentHandle env);
  /// \brief With the copies somewhere else (e.g. MPI ranks); env.train is not stepped.
  PpoTrainer(const TrainingConfig& config, EnvironmentHandle env,
             std::unique_ptr<Rollouts> rollouts);
  ~PpoTrainer();

  /// \brief Fine-tuning: takes the mean network of a policy file or checkpoint (and the value
  /// network and log std of a PPO checkpoint) before the first step.
  void init(const std::filesystem::path& policy_or_checkpoint) override;
  /// \brief Restores a checkpoint written by saveCheckpoint() for the same ppo configuration,
  /// environment spec and trainer.envs.
  void resume(const std::filesystem::path& checkpoint) override;
  TrainerResult run(const ProgressCallback& progress = {}) override;
  void saveCheckpoint(const std::filesystem::path& path) const override;
  /// \brief Writes the mean network as a policy file (its deterministic action is the mean).
  void savePolicy(const std::filesystem::path& path) const override;

  const PpoAgent& agent() const { return agent_; }
  std::int64_t step() const { return step_; }
  std::int64_t episodes() const { return episodes_; }
  std::int64_t iterations() const { return iterations_; }
  const std::string& specJson() const { return env_.spec_json; }

 private:
  struct LogSums {
    double value = 0.0;  ///< of the mean value estimate per iteration
    std::int64_t iterations = 0;
    PpoLossSums losses;
  };

  PpoTrainer(const TrainingConfig& config, EnvironmentHandle env,
             std::unique_ptr<Rollouts> rollouts, core::Rng seeds);
  void collect();
  void learn();
  TrainerStatus status(std::optional<Evaluation> evaluation, double interval_s,
                       std::int64_t interval_steps, double elapsed_s) const;

  TrainingConfig config_;
  EnvironmentHandle env_;
  std::unique_ptr<nn::WorkerPool> pool_;
  std::unique_ptr<Rollouts> rollouts_;
  PpoAgent agent_;
  EpisodeSlots slots_;
  EpisodeWindow window_;
  std::int64_t step_ = 0;
  std::int64_t episodes_ = 0;
  std::int64_t iterations_ = 0;
  LogSums log_sums_;
  // The rollout of the current iteration, round by round (index t * envs + e).
  Eigen::MatrixXf obs_, actions_;
  Eigen::RowVectorXf log_prob_, values_, rewards_, next_values_;
  std::vector<std::uint8_t> ended_;
};

}  // namespace hybridnav::learning
