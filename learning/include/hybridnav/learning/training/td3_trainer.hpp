#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hybridnav/core/random.hpp"
#include "hybridnav/learning/algorithms/ppo.hpp"
#include "hybridnav/learning/algorithms/td3.hpp"
#include "hybridnav/learning/buffers/episode_slots.hpp"
#include "hybridnav/learning/buffers/replay_buffer.hpp"
#include "hybridnav/learning/buffers/rollouts.hpp"
#include "hybridnav/learning/envs/env_registry.hpp"
#include "hybridnav/learning/training/evaluation.hpp"
#include "hybridnav/nn/worker_pool.hpp"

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

/// \brief Off-policy TD3 training with evaluation, CSV logs, checkpoints and fine-tuning.
///
/// Each step: a uniform random action during the warm-up (Td3Config::warmup_steps), afterwards
/// the actor plus Gaussian exploration noise on its schedule; the transition goes into the
/// replay buffer; past the warm-up, every train_freq steps, gradient_steps updates on uniform
/// minibatches (as SB3 and trainTd3). Training episode seeds are drawn below kFirstHeldOutSeed;
/// evaluations run the deterministic actor on the held-out seeds eval_seed + e. The library
/// prints nothing: progress goes to the callback, the log to the CSV file with columns step,
/// episode_return, success_rate, collision_rate, timeout_rate (over the stats window), mean_q,
/// actor_loss, critic_loss (means since the previous row), steps_per_s, eval_return, eval_success
/// (empty when not evaluated at that step).
///
/// Checkpoints (safetensors, written atomically) hold every network (actor, critics, targets),
/// every Adam state, the replay buffer with its ring index, the RNG states, the step, update and
/// episode counters, the current episode (its seed, actions so far, return) and the
/// environments' persistent state, so that resume() continues exactly: N steps straight and
/// N/2 + checkpoint + resume to N give bit-identical networks. The exploration schedule is a
/// function of the step counter.
class Td3Trainer final : public TrainingRun {
 public:
  /// \brief Builds the environment with makeEnvironment(config.env_yaml, config.base_dir) and a
  /// freshly initialised agent; InputError (prefixed with config.source) on bad input.
  explicit Td3Trainer(const TrainingConfig& config);
  /// \brief The same with an environment built elsewhere (env.train and env.eval required;
  /// env.make_train too when trainer.envs > 1).
  Td3Trainer(const TrainingConfig& config, EnvironmentHandle env);
  /// \brief The same with the training slots somewhere else (e.g. MPI ranks): `rollouts`
  /// must hold trainer.envs slots of env.train's dimensions; env.train is not stepped.
  Td3Trainer(const TrainingConfig& config, EnvironmentHandle env,
             std::unique_ptr<Rollouts> rollouts);
  ~Td3Trainer();

  /// \brief Fine-tuning (e.g. transfer to new scenes): before the first step, takes the actor of
  /// a policy file, or actor and critics of a checkpoint (their optimiser states, buffer and
  /// counters are not taken). Fresh critics start from this trainer's seed. Afterwards the
  /// warm-up uses the loaded actor with exploration noise instead of random actions, and the
  /// first trainer.actor_freeze_updates updates train only the critics (the actor's step size is
  /// zero; its Adam state is reset when they end). The spec and the actor architecture must match
  /// this configuration (InputError naming the first difference).
  void init(const std::filesystem::path& policy_or_checkpoint) override;

  /// \brief Restores a checkpoint written by saveCheckpoint() for the same td3 configuration and
  /// environment spec (InputError naming the first difference otherwise); run() then continues
  /// to trainer.steps.
  void resume(const std::filesystem::path& checkpoint) override;

  /// \brief Trains until trainer.steps, evaluating, logging and checkpointing on the way; the
  /// callback receives every report.
  TrainerResult run(const ProgressCallback& progress = {}) override;

  /// \brief Writes a checkpoint atomically.
  void saveCheckpoint(const std::filesystem::path& path) const override;
  /// \brief Writes the current actor as a policy file with the spec and config (savePolicy).
  void savePolicy(const std::filesystem::path& path) const override;

  const Td3Agent& agent() const { return agent_; }
  const ReplayBuffer& buffer() const { return buffer_; }
  std::int64_t step() const { return step_; }
  std::int64_t episodes() const { return episodes_; }
  const std::string& specJson() const { return env_.spec_json; }
  const TrainingConfig& config() const { return config_; }

 private:
  struct LogSums {
    double q = 0.0, critic_loss = 0.0, actor_loss = 0.0;
    std::int64_t updates = 0, actor_updates = 0;
  };
  /// The learner's record of one slot's current episode (what a checkpoint needs to rebuild it).
  struct SlotBook {
    core::Rng episode_rng;   // draws the slot's training episode seeds
    std::uint64_t seed = 0;  // reset seed of the current episode
    std::string env_state;   // the slot's persistentState() before that reset
    std::vector<float> actions;
    double episode_return = 0.0;
    Eigen::VectorXf obs;
  };

  Td3Trainer(const TrainingConfig& config, EnvironmentHandle env,
             std::unique_ptr<Rollouts> rollouts, core::Rng seeds);
  void chooseActions(int active);
  void stepRound();
  void updateOnce();
  Evaluation evaluateNow();
  TrainerStatus status(std::optional<Evaluation> evaluation, double interval_s,
                       std::int64_t interval_steps, double elapsed_s) const;

  TrainingConfig config_;
  EnvironmentHandle env_;
  std::unique_ptr<nn::WorkerPool> pool_;
  std::unique_ptr<Rollouts> rollouts_;
  Td3Agent agent_;
  ReplayBuffer buffer_;
  core::Rng sample_rng_;
  EpisodeSlots slots_;
  Batch batch_;

  std::int64_t step_ = 0;
  std::int64_t episodes_ = 0;
  bool from_policy_ = false;  // init() was called: warm-up explores with the loaded actor
  // The current round.
  Eigen::MatrixXf round_obs_;
  std::vector<SlotRequest> requests_;
  std::vector<SlotReply> replies_;
  // Statistics.
  EpisodeWindow window_;
  LogSums log_sums_;
};

}  // namespace hybridnav::learning
