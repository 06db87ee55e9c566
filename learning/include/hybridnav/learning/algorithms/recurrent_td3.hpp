#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "hybridnav/core/random.hpp"
#include "hybridnav/learning/algorithms/td3.hpp"
#include "hybridnav/learning/buffers/sequence_replay.hpp"
#include "hybridnav/learning/envs/environment.hpp"
#include "hybridnav/nn/recurrent_mlp.hpp"

namespace hybridnav::learning {

/// \brief Hyperparameters of RecurrentTd3Agent and of trainRecurrentTd3. Actions and noise
/// scales as in Td3Config (fractions of the action half-range).
struct RecurrentTd3Config {
  // Networks: actor and each critic have their own recurrent layer and MLP head.
  nn::RecurrentCell cell = nn::RecurrentCell::Lstm;  ///< LSTM or GRU
  int recurrent_hidden = 64;                         ///< hidden units of each recurrent layer
  int recurrent_rows = 0;  ///< leading observation rows the recurrent layers read (0: all); the
                           ///< rest (goal, last action) and a critic's action go to the heads
  std::vector<int> actor_hidden{256, 256};   ///< actor head widths (ReLU), tanh output
  std::vector<int> critic_hidden{256, 256};  ///< critic head widths (ReLU), linear output

  // Algorithm.
  int num_critics = 2;             ///< 2: clipped double-Q; 1: single critic; k: min of k
  float gamma = 0.99f;             ///< discount per environment step, in [0, 1]
  float tau = 0.005f;              ///< Polyak rate of the target networks, (0, 1]
  double actor_lr = 1e-3;          ///< Adam learning rate of the actor
  double critic_lr = 1e-3;         ///< Adam learning rate of each critic
  double adam_beta1 = 0.9;         ///< Adam first-moment decay
  double adam_beta2 = 0.999;       ///< Adam second-moment decay
  double adam_eps = 1e-8;          ///< Adam epsilon
  int batch_size = 32;             ///< sequences per gradient update
  int burn_in = 10;                ///< leading steps per sequence that only warm up the state
  int train_length = 20;           ///< steps per sequence that are trained on, after the burn-in
  int policy_delay = 2;            ///< critic updates per actor and target update
  float target_noise = 0.2f;       ///< std of the target-policy smoothing noise (0: none)
  float target_noise_clip = 0.5f;  ///< the smoothing noise is clipped to +-this
  float exploration_noise = 0.1f;  ///< std of the Gaussian exploration noise

  // Data collection (trainRecurrentTd3).
  std::int64_t buffer_size = 1'000'000;  ///< replay capacity, transitions
  std::int64_t warmup_steps = 10'000;    ///< uniform random actions, no updates
  int train_freq = 1;                    ///< environment steps between update rounds
  int gradient_steps = 1;                ///< gradient updates per round

  /// \brief Throws InputError naming the field when a value is out of range.
  void validate() const;
};

/// \brief TD3 with recurrent actor and critics trained on stored sequences (recurrent
/// deterministic policy gradients, Heess et al. 2015, "Memory-based control with recurrent
/// neural networks"; R2D2's burn-in from a zero state, Kapturowski et al. 2019; TD3's clipped
/// double-Q and delayed, smoothed targets, Fujimoto et al. 2018).
///
/// The actor is pi(h^pi_t) and each critic Q_k(h^k_t, a_t), where every network's recurrent
/// layer runs over the observations of the episode so far (the leading recurrent_rows of each)
/// and the action enters a critic's head only. An update samples sequences (SequenceReplay),
/// burns every network in on the first burn_in steps without gradient, and trains on the
/// remaining train_length steps, masking padding. Each critic has its own Adam state.
class RecurrentTd3Agent {
 public:
  using State = nn::RecurrentMlp::State;

  /// \brief Builds and initialises the networks; throws InputError on a bad config or size.
  RecurrentTd3Agent(int observation_dim, int action_dim, const RecurrentTd3Config& config,
                    std::uint64_t seed);

  /// \brief The actor's state at an episode start (zeros).
  State initialState() const { return actor_.zeroState(1); }
  /// \brief Deterministic action pi(h) in [-1, 1]^n after observing obs; advances `state`.
  Eigen::VectorXf act(const Eigen::Ref<const Eigen::VectorXf>& obs, State& state);
  /// \brief act() + N(0, exploration_noise^2) per dimension, clipped to [-1, 1].
  Eigen::VectorXf explore(const Eigen::Ref<const Eigen::VectorXf>& obs, State& state);
  /// \brief Uniform random action in [-1, 1]^n (warm-up).
  Eigen::VectorXf randomAction();

  /// \brief One gradient step on a batch of sequences with config().burn_in burn-in steps and
  /// config().train_length trained steps.
  Td3UpdateInfo update(const SequenceBatch& batch);

  int observationDim() const { return observation_dim_; }
  int actionDim() const { return action_dim_; }
  const RecurrentTd3Config& config() const { return config_; }
  int numCritics() const { return static_cast<int>(critics_.size()); }
  std::int64_t updates() const { return updates_; }

  nn::RecurrentMlp& actor() { return actor_; }
  const nn::RecurrentMlp& actor() const { return actor_; }
  const nn::RecurrentMlp& actorTarget() const { return actor_target_; }
  nn::RecurrentMlp& critic(int k) { return critics_.at(static_cast<std::size_t>(k)); }
  const nn::RecurrentMlp& critic(int k) const { return critics_.at(static_cast<std::size_t>(k)); }
  const nn::RecurrentMlp& criticTarget(int k) const {
    return critic_targets_.at(static_cast<std::size_t>(k));
  }

 private:
  void checkBatch(const SequenceBatch& b) const;
  void computeTargets(const SequenceBatch& b);
  void criticStep(std::size_t k, const SequenceBatch& b, Td3UpdateInfo& info);
  float actorStep(const SequenceBatch& b);
  const Eigen::MatrixXf& criticInput(const Eigen::Ref<const Eigen::MatrixXf>& obs,
                                     const Eigen::Ref<const Eigen::MatrixXf>& trained_actions,
                                     Eigen::Index burn_in_cols);

  RecurrentTd3Config config_;
  int observation_dim_;
  int action_dim_;
  core::Rng rng_;
  std::int64_t updates_ = 0;
  nn::RecurrentMlp actor_, actor_target_;
  std::vector<nn::RecurrentMlp> critics_, critic_targets_;
  nn::RecurrentMlpAdam actor_optimizer_;
  std::vector<nn::RecurrentMlpAdam> critic_optimizers_;

  // Work buffers of one update.
  nn::RecurrentMlp::Workspace actor_ws_, target_ws_, critic_ws_;
  nn::RecurrentMlp::Gradients grads_;
  Eigen::MatrixXf critic_input_, next_action_, next_q_, dq_;
  Eigen::RowVectorXf observed_, mask_, target_;
  float count_ = 0.0f;  // real trained transitions in the batch
};

}  // namespace hybridnav::learning
