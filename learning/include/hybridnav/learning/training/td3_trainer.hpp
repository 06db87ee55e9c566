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
#include "hybridnav/learning/buffers/replay_buffer.hpp"
#include "hybridnav/learning/buffers/rollouts.hpp"
#include "hybridnav/learning/envs/env_registry.hpp"
#include "hybridnav/learning/training/episode_slots.hpp"
#include "hybridnav/learning/training/evaluation.hpp"
#include "hybridnav/learning/training/training_run.hpp"
#include "hybridnav/nn/worker_pool.hpp"

namespace hybridnav::learning {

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
