#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "hybridnav/core/random.hpp"
#include "hybridnav/learning/buffers/replay_buffer.hpp"
#include "hybridnav/nn/adam.hpp"
#include "hybridnav/nn/network.hpp"
#include "hybridnav/nn/worker_pool.hpp"

namespace hybridnav::learning {

/// \brief Hyperparameters of Td3Agent and of the loops that feed it.
///
/// Actions are the actor's tanh outputs in [-1, 1]^n (the environment maps them to its own
/// units), so every noise scale is a fraction of the action half-range, which here is also the
/// action unit. Defaults follow Fujimoto et al. 2018 and Stable-Baselines3 where they agree.
struct Td3Config {
  // Networks.
  std::vector<int> actor_hidden{400, 300};   ///< actor hidden widths (ReLU), tanh output
  std::vector<int> critic_hidden{400, 300};  ///< hidden widths of each critic (ReLU), linear output
  std::optional<nn::ConvEncoder> encoder;    ///< Conv1d stages over the observation's scan block in
                                             ///< actor and critics (each its own); none: plain MLPs

  // Algorithm.
  int num_critics = 2;        ///< 2: clipped double-Q (TD3); 1: single critic (DDPG); k: min of k
  float gamma = 0.99f;        ///< discount per environment step, in [0, 1]
  float tau = 0.005f;         ///< Polyak rate of the target networks per target update, (0, 1]
  double actor_lr = 1e-3;     ///< Adam learning rate of the actor
  double critic_lr = 1e-3;    ///< Adam learning rate of each critic
  double adam_beta1 = 0.9;    ///< Adam first-moment decay (PyTorch default)
  double adam_beta2 = 0.999;  ///< Adam second-moment decay (PyTorch default)
  double adam_eps = 1e-8;     ///< Adam epsilon (PyTorch default); Adam settings are double
                              ///< like Python floats, see AdamConfig
  int batch_size = 256;       ///< transitions per gradient update
  int policy_delay = 2;       ///< critic updates per actor and target update (DDPG: 1)
  float target_noise = 0.2f;  ///< std of the target-policy smoothing noise (0: none)
  float target_noise_clip = 0.5f;            ///< the smoothing noise is clipped to +-this
  float exploration_noise = 0.1f;            ///< std of the Gaussian exploration noise at step 0
  float exploration_noise_final = 0.1f;      ///< its std once the decay is over
  std::int64_t exploration_decay_steps = 0;  ///< env steps of the linear decay; 0: constant

  // Data collection (training loops).
  std::int64_t buffer_size = 1'000'000;  ///< replay capacity, transitions
  std::int64_t warmup_steps = 10'000;  ///< uniform random actions, no updates (SB3 learning_starts)
  int train_freq = 1;                  ///< environment steps between update rounds
  int gradient_steps = 1;              ///< gradient updates per round
  /// \brief The minibatch is split into this many equal parts whose gradients are computed
  /// independently (in parallel on the trainer's workers) and summed in order, so the result
  /// depends on this number but not on the number of threads. 1: one product per layer.
  int gradient_chunks = 1;

  /// \brief Throws InputError naming the field when a value is out of range.
  void validate() const;
  /// \brief DDPG as a configuration of TD3: one critic, no target smoothing, delay 1.
  static Td3Config ddpg();
};

/// \brief What one update did, for logs.
struct Td3UpdateInfo {
  float critic_loss = 0.0f;         ///< MSE of the critics against the target, averaged
  std::optional<float> actor_loss;  ///< -mean Q1(s, pi(s)) when the actor was updated
  float mean_q = 0.0f;              ///< mean Q1(s, a) over the batch before the step
  float mean_target = 0.0f;         ///< mean target y over the batch
};

/// \brief y = r + gamma (1 - terminated) min_k next_q(k, :) per column; next_q has one row per
/// critic (one row: no minimum). A truncated transition bootstraps like any non-terminal one.
void clippedDoubleQTarget(const Eigen::RowVectorXf& reward, const Eigen::RowVectorXf& terminated,
                          const Eigen::MatrixXf& next_q, float gamma, Eigen::RowVectorXf& y);

/// \brief Twin Delayed DDPG (Fujimoto, van Hoof, Meger: "Addressing Function Approximation
/// Error in Actor-Critic Methods", ICML 2018), with DDPG (Lillicrap et al. 2016) as a
/// configuration.
///
/// Critics take [observation; action]. Each critic has its own Adam state. All randomness
/// (initialisation, exploration, smoothing noise) comes from one Rng seeded at construction.
class Td3Agent {
 public:
  /// \brief Builds and initialises the networks; throws InputError on a bad config or size.
  Td3Agent(int observation_dim, int action_dim, const Td3Config& config, std::uint64_t seed);

  /// \brief Deterministic action pi(obs) in [-1, 1]^n.
  Eigen::VectorXf act(const Eigen::Ref<const Eigen::VectorXf>& obs);
  /// \brief pi(obs) + N(0, explorationSigma(step)^2) per dimension, clipped to [-1, 1].
  Eigen::VectorXf explore(const Eigen::Ref<const Eigen::VectorXf>& obs, std::int64_t step);
  /// \brief Uniform random action in [-1, 1]^n (warm-up).
  Eigen::VectorXf randomAction();
  /// \brief Exploration std after `step` environment steps (linear decay schedule).
  float explorationSigma(std::int64_t step) const;

  /// \brief One gradient step on a batch (Fujimoto's TD3.train()); the gradient_chunks parts
  /// of the batch run on `pool` when given (the same result either way).
  Td3UpdateInfo update(const Batch& batch, nn::WorkerPool* pool = nullptr);
  /// \brief Targets y = r + gamma (1 - terminated) min_k Q'_k(s', clip(pi'(s') + noise, -1, 1)),
  /// noise = clip(N(0, target_noise^2), +-target_noise_clip) drawn per sample and dimension.
  /// The result refers to an internal buffer, valid until the next call.
  const Eigen::RowVectorXf& computeTarget(const Batch& batch);

  int observationDim() const { return observation_dim_; }
  int actionDim() const { return action_dim_; }
  const Td3Config& config() const { return config_; }
  int numCritics() const { return static_cast<int>(critics_.size()); }
  /// \brief Gradient updates so far (drives the policy delay).
  std::int64_t updates() const { return updates_; }
  void setUpdates(std::int64_t updates) { updates_ = updates; }

  nn::Mlp& actor() { return actor_; }
  const nn::Mlp& actor() const { return actor_; }
  nn::Mlp& actorTarget() { return actor_target_; }
  const nn::Mlp& actorTarget() const { return actor_target_; }
  nn::Mlp& critic(int k) { return critics_.at(static_cast<std::size_t>(k)); }
  const nn::Mlp& critic(int k) const { return critics_.at(static_cast<std::size_t>(k)); }
  nn::Mlp& criticTarget(int k) { return critic_targets_.at(static_cast<std::size_t>(k)); }
  const nn::Mlp& criticTarget(int k) const {
    return critic_targets_.at(static_cast<std::size_t>(k));
  }
  nn::Adam& actorOptimizer() { return actor_optimizer_; }
  const nn::Adam& actorOptimizer() const { return actor_optimizer_; }
  nn::Adam& criticOptimizer(int k) { return critic_optimizers_.at(static_cast<std::size_t>(k)); }
  const nn::Adam& criticOptimizer(int k) const {
    return critic_optimizers_.at(static_cast<std::size_t>(k));
  }
  core::Rng& rng() { return rng_; }
  const core::Rng& rng() const { return rng_; }

 private:
  /// Work buffers of one part (chunk) of the minibatch: its own activation caches and
  /// gradients, so that parts can run on different threads.
  struct Lane {
    nn::Mlp::Workspace actor, actor_target;
    std::vector<nn::Mlp::Workspace> critics, critic_targets;
    Eigen::MatrixXf state_action, next_action, next_q, dq;
    Eigen::RowVectorXf target;
    std::vector<Eigen::VectorXf> critic_grads;
    Eigen::VectorXf actor_grads;
    float q_sum = 0.0f, target_sum = 0.0f;  // over this part
    std::vector<float> squared_error;       // per critic, over this part
  };

  void drawTargetNoise(int n);
  void laneTarget(Lane& lane, const Batch& b, Eigen::Index lo, Eigen::Index len);
  void laneCritics(Lane& lane, const Batch& b, Eigen::Index lo, Eigen::Index len, float n);
  void laneActor(Lane& lane, const Batch& b, Eigen::Index lo, Eigen::Index len, float n);
  const Eigen::MatrixXf& criticInput(Lane& lane, const Eigen::Ref<const Eigen::MatrixXf>& obs,
                                     const Eigen::Ref<const Eigen::MatrixXf>& action);

  Td3Config config_;
  int observation_dim_;
  int action_dim_;
  core::Rng rng_;
  std::int64_t updates_ = 0;
  nn::Mlp actor_, actor_target_;
  std::vector<nn::Mlp> critics_, critic_targets_;
  nn::Adam actor_optimizer_;
  std::vector<nn::Adam> critic_optimizers_;
  std::vector<Lane> lanes_;    // one per gradient chunk
  Eigen::MatrixXf noise_;      // target smoothing noise of the batch, drawn in column order
  Eigen::RowVectorXf target_;  // computeTarget()'s result
};

}  // namespace hybridnav::learning
