#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "hybridnav/learning/algorithms/ppo.hpp"
#include "hybridnav/learning/algorithms/td3.hpp"
#include "hybridnav/learning/buffers/rollouts.hpp"
#include "hybridnav/learning/training/evaluation.hpp"

/// What every trainer shares: the training config, the progress report, the result, the
/// TrainingRun interface the command line drives, and the factory of the config's trainer.
namespace hybridnav::learning {

/// \brief Settings of the training run around Td3Agent (the warm-up is Td3Config::warmup_steps).
struct TrainerConfig {
  std::int64_t steps = 100'000;      ///< environment steps in total, resumed ones included
  std::int64_t eval_every = 10'000;  ///< steps between evaluations; 0: only the final one
  int eval_episodes = 10;            ///< deterministic episodes per evaluation
  std::uint64_t eval_seed = kFirstHeldOutSeed;  ///< evaluation episode e resets with eval_seed + e
                                                ///< (held out: >= kFirstHeldOutSeed)
  std::int64_t checkpoint_every = 0;            ///< steps between checkpoints; 0: only at the end
  std::filesystem::path checkpoint;             ///< checkpoint file; empty: none
  std::filesystem::path log;                    ///< CSV log file; empty: none
  std::int64_t log_every = 1'000;               ///< steps between CSV rows and progress reports
  int stats_window = 100;                 ///< finished training episodes in the running statistics
  std::int64_t actor_freeze_updates = 0;  ///< after init(): updates that train only the critics
  std::uint64_t seed = 0;  ///< seeds the networks, exploration, minibatches and training episodes
  /// \brief Environment copies stepped in lock-step: each round every copy takes one step
  /// with the same actor (one batched forward), then the updates due for those steps run.
  /// Part of the run's definition: 1 is the classic one-environment loop.
  int envs = 1;
  /// \brief Threads that step the copies and compute the td3.gradient_chunks parts of each
  /// update. The result is bit-identical for any number (lock-step collection).
  int workers = 1;

  /// \brief Throws InputError naming the field when a value is out of range.
  void validate() const;
};

/// \brief The learning algorithm of a training run.
enum class Algorithm {
  Td3,   ///< TD3 / DDPG (Td3Trainer): off-policy, replay
  Ppo,   ///< PPO (PpoTrainer): on-policy, lock-step rollouts of every environment copy
  Appo,  ///< asynchronous PPO (AppoTrainer): a worker per task pushes rollouts to a queue
};

/// \brief "td3", "ppo" or "appo".
const char* algorithmName(Algorithm a);

/// \brief A whole training setup: the `td3:` or `ppo:`, `trainer:` and `env:` blocks of a
/// training config.
struct TrainingConfig {
  Algorithm algorithm = Algorithm::Td3;
  Td3Config td3;
  PpoConfig ppo;  ///< ppo and appo
  AppoConfig appo;
  TrainerConfig trainer;
  std::string env_yaml = "type: pendulum";  ///< the env: block as YAML, for makeEnvironment
  std::filesystem::path base_dir = ".";     ///< relative paths in env_yaml resolve against this
  std::string source;                       ///< the file it came from, for messages

  /// \brief The algorithm's config and trainer.validate().
  void validate() const;
};

/// \brief One progress report (every TrainerConfig::log_every steps and after evaluations).
struct TrainerStatus {
  std::int64_t step = 0;
  std::int64_t total_steps = 0;
  std::int64_t episodes = 0;  ///< finished training episodes
  std::int64_t updates = 0;   ///< gradient updates
  double steps_per_s = 0.0;   ///< since the previous report
  double eta_s = 0.0;         ///< remaining steps at that rate
  double elapsed_s = 0.0;     ///< wall-clock time of this run() so far
  // Over the last stats_window finished training episodes (rates 0 before the first).
  std::optional<double> mean_return;
  double success_rate = 0.0;
  double collision_rate = 0.0;
  double timeout_rate = 0.0;
  // Means over the updates since the previous report (PPO: mean_q is the mean value estimate,
  // actor_loss the clipped surrogate loss, critic_loss the value loss).
  std::optional<double> mean_q;
  std::optional<double> actor_loss;
  std::optional<double> critic_loss;
  std::optional<double> entropy;         ///< PPO: policy entropy per sample (nats)
  std::optional<double> approx_kl;       ///< PPO: mean approximate KL of the updates
  std::optional<double> clip_fraction;   ///< PPO: share of samples whose ratio was clipped
  std::optional<Evaluation> evaluation;  ///< set when an evaluation ran at this step
};

using ProgressCallback = std::function<void(const TrainerStatus&)>;

/// \brief Outcome of Td3Trainer::run.
struct TrainerResult {
  Evaluation final_eval;      ///< deterministic evaluation after the last step
  std::int64_t steps = 0;     ///< environment steps in total (resumed ones included)
  std::int64_t updates = 0;   ///< gradient updates in total
  std::int64_t episodes = 0;  ///< finished training episodes in total
  double seconds = 0.0;       ///< wall-clock time of this run()
};

/// \brief A training run of any algorithm, as the command line drives it.
class TrainingRun {
 public:
  virtual ~TrainingRun() = default;
  /// \brief Fine-tuning from a policy file or checkpoint, before the first step.
  virtual void init(const std::filesystem::path& policy_or_checkpoint) = 0;
  /// \brief Continues exactly from a checkpoint of the same configuration.
  virtual void resume(const std::filesystem::path& checkpoint) = 0;
  /// \brief Trains until trainer.steps.
  virtual TrainerResult run(const ProgressCallback& progress) = 0;
  virtual void saveCheckpoint(const std::filesystem::path& path) const = 0;
  virtual void savePolicy(const std::filesystem::path& path) const = 0;
};

/// \brief The trainer of config.algorithm (Td3Trainer for td3, PpoTrainer for ppo, AppoTrainer
/// for appo), with its
/// environment built from the config and, when given, its rollout slots elsewhere.
std::unique_ptr<TrainingRun> makeTrainingRun(const TrainingConfig& config,
                                             std::unique_ptr<Rollouts> rollouts = nullptr);

}  // namespace hybridnav::learning
