#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "hybridnav/core/random.hpp"
#include "hybridnav/nn/adam.hpp"
#include "hybridnav/nn/network.hpp"

namespace hybridnav::learning {

/// \brief Hyperparameters of PpoAgent and of the loop that collects its rollouts. Defaults are
/// Stable-Baselines3's PPO defaults where it has one (n_steps 2048, batch 64, 10 epochs,
/// clip 0.2, GAE lambda 0.95, vf_coef 0.5, max_grad_norm 0.5, Adam lr 3e-4 with eps 1e-5,
/// tanh 64-64 networks with orthogonal initialisation).
///
/// Actions live in [-1, 1]^n like TD3's: the Gaussian's samples are clipped to that box before
/// the environment sees them (its log-probability is of the unclipped sample, as in SB3).
struct PpoConfig {
  // Networks.
  std::vector<int> actor_hidden{64, 64};   ///< widths of the mean network (linear output)
  std::vector<int> critic_hidden{64, 64};  ///< widths of the value network (linear output)
  nn::Activation activation = nn::Activation::Tanh;  ///< hidden activation of both (Tanh or Relu)
  double log_std_init = 0.0;  ///< initial state-independent log standard deviation per action
  bool ortho_init = true;     ///< orthogonal weights (gain sqrt 2, 0.01 policy, 1 value), 0 bias
  std::optional<nn::ConvEncoder> encoder;  ///< Conv1d stages over the scan block in front of both
                                           ///< networks (each its own); none: plain MLPs

  // Rollouts.
  int steps_per_env = 2048;  ///< rollout length per environment copy (SB3 n_steps)
  float gamma = 0.99f;       ///< discount per step
  float gae_lambda = 0.95f;  ///< GAE(lambda)

  // Update.
  int epochs = 10;             ///< passes over each rollout
  int minibatch_size = 64;     ///< samples per gradient step
  float clip_range = 0.2f;     ///< epsilon of the clipped surrogate
  float clip_range_vf = 0.0f;  ///< 0: no value clipping; else the clip of V around its old value
  float ent_coef = 0.0f;       ///< weight of the entropy bonus
  float vf_coef = 0.5f;        ///< weight of the value loss (mean squared error)
  float max_grad_norm = 0.5f;  ///< global gradient norm clip over all parameters (0: none)
  bool normalize_advantage = true;  ///< per minibatch: (A - mean) / (std + 1e-8)
  float target_kl = 0.0f;           ///< stop an update's epochs once approx KL exceeds
                                    ///< 1.5 x this (SB3); 0: never
  double learning_rate = 3e-4;      ///< Adam step size (of every parameter group)
  bool anneal_lr = false;           ///< decay it linearly to 0 over the run
  double adam_eps = 1e-5;           ///< SB3's PPO epsilon

  /// \brief Throws InputError naming the field when a value is out of range.
  void validate() const;
};

/// \brief Settings of asynchronous PPO (AppoTrainer) beyond the ppo: block.
struct AppoConfig {
  /// \brief Rollout segments (ppo.steps_per_env steps of one worker each) per update, of the
  /// workers in rotation (appoSchedule); 0: one from every worker (then it is synchronous PPO
  /// with a worker per task). Fewer lets the other workers go on collecting with older policies,
  /// as stale as the rotation makes them.
  int min_segments = 0;
  /// \brief Throws InputError when min_segments is negative or exceeds the workers.
  void validate(int workers) const;
};

/// \brief A minibatch of rollout samples, one per column.
struct PpoBatch {
  Eigen::MatrixXf obs;            ///< observation_dim x n
  Eigen::MatrixXf actions;        ///< action_dim x n, the unclipped Gaussian samples
  Eigen::RowVectorXf log_prob;    ///< log pi_old(a | s) when collected
  Eigen::RowVectorXf advantages;  ///< GAE advantages (normalised per batch by the update)
  Eigen::RowVectorXf returns;     ///< advantages + old values: the value targets
  Eigen::RowVectorXf values;      ///< V_old(s) when collected (for value clipping)
  int size() const { return static_cast<int>(obs.cols()); }
};

/// \brief Losses and diagnostics of one PPO gradient step.
struct PpoLossInfo {
  double loss = 0.0;           ///< policy + vf_coef value - ent_coef entropy
  double policy_loss = 0.0;    ///< -mean min(r A, clip(r, 1 -+ eps) A)
  double value_loss = 0.0;     ///< mean (R - V)^2, or of the worse of clipped and unclipped
  double entropy = 0.0;        ///< entropy of the Gaussian per sample (nats)
  double approx_kl = 0.0;      ///< mean (r - 1) - log r
  double clip_fraction = 0.0;  ///< share of samples with |r - 1| > eps
  bool applied = true;         ///< false: approx_kl exceeded 1.5 x target_kl, no step was taken
};

/// \brief The PPO loss on a batch and its gradient with respect to the mean network, the
/// log standard deviations and the value network (the clipped surrogate of Schulman et al.
/// 2017, value loss optionally clipped as in OpenAI baselines' ppo2, entropy bonus). Gradients
/// are written into `actor_grads`, `log_std_grads` and `critic_grads`. Templated so that a test
/// can check it in double precision against finite differences.
template <class Scalar>
PpoLossInfo ppoLoss(nn::BasicMlp<Scalar>& actor,
                    const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& log_std,
                    nn::BasicMlp<Scalar>& critic, const PpoBatch& batch, const PpoConfig& config,
                    Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& actor_grads,
                    Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& log_std_grads,
                    Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& critic_grads);

/// \brief GAE(lambda) advantages over a rollout of `envs` copies stored round by round (index
/// t * envs + e). `next_values[i]` is the value of the state after step i: 0 when step i
/// reached a terminal state, V(final observation) when a time limit cut it, otherwise V of the
/// next step's state (or of the state after the rollout). `ended[i]` marks steps after which
/// the episode was over (terminated or truncated): the advantage does not flow across them.
/// A_i = delta_i + gamma lambda (1 - ended_i) A_{i + envs}, delta_i = r_i + gamma
/// next_values_i - values_i.
Eigen::RowVectorXf gaeAdvantages(const Eigen::RowVectorXf& rewards,
                                 const Eigen::RowVectorXf& values,
                                 const Eigen::RowVectorXf& next_values,
                                 const std::vector<std::uint8_t>& ended, int envs, float gamma,
                                 float lambda);

/// \brief Gaussian log-density of `actions` under mean `mean` and per-row log std, per column.
Eigen::RowVectorXf gaussianLogProb(const Eigen::MatrixXf& actions, const Eigen::MatrixXf& mean,
                                   const Eigen::VectorXf& log_std);

/// \brief Proximal Policy Optimization (Schulman, Wolski, Dhariwal, Radford, Klimov 2017) with a
/// diagonal Gaussian policy whose log standard deviation does not depend on the state.
///
/// The mean network and the value network are separate MLPs; each parameter group (mean
/// network, log std, value network) has its own Adam state with the same settings, which is
/// the same as one Adam over all of them. All randomness (initialisation, action sampling,
/// minibatch order) comes from one Rng seeded at construction.
class PpoAgent {
 public:
  PpoAgent(int observation_dim, int action_dim, const PpoConfig& config, std::uint64_t seed);

  /// \brief Samples actions for a batch of observations: fills `actions` (unclipped samples),
  /// `log_prob` and `values`; draws the noise column by column.
  void sample(const Eigen::MatrixXf& obs, Eigen::MatrixXf& actions, Eigen::RowVectorXf& log_prob,
              Eigen::RowVectorXf& values);
  /// \brief V(s) per column.
  Eigen::RowVectorXf value(const Eigen::MatrixXf& obs);
  /// \brief The deterministic action: the mean, clipped to [-1, 1].
  Eigen::VectorXf act(const Eigen::Ref<const Eigen::VectorXf>& obs);

  /// \brief One gradient step on a minibatch (loss, global gradient-norm clip, Adam).
  PpoLossInfo update(const PpoBatch& batch);
  /// \brief Sets the Adam step size of every group (learning-rate annealing).
  void setLearningRate(double lr);

  int observationDim() const { return observation_dim_; }
  int actionDim() const { return action_dim_; }
  const PpoConfig& config() const { return config_; }
  nn::Mlp& actor() { return actor_; }
  const nn::Mlp& actor() const { return actor_; }
  nn::Mlp& critic() { return critic_; }
  const nn::Mlp& critic() const { return critic_; }
  Eigen::VectorXf& logStd() { return log_std_; }
  const Eigen::VectorXf& logStd() const { return log_std_; }
  nn::Adam& actorOptimizer() { return actor_adam_; }
  const nn::Adam& actorOptimizer() const { return actor_adam_; }
  nn::Adam& logStdOptimizer() { return log_std_adam_; }
  const nn::Adam& logStdOptimizer() const { return log_std_adam_; }
  nn::Adam& criticOptimizer() { return critic_adam_; }
  const nn::Adam& criticOptimizer() const { return critic_adam_; }
  core::Rng& rng() { return rng_; }
  const core::Rng& rng() const { return rng_; }
  std::int64_t updates() const { return updates_; }
  void setUpdates(std::int64_t updates) { updates_ = updates; }

 private:
  PpoConfig config_;
  int observation_dim_;
  int action_dim_;
  core::Rng rng_;
  nn::Mlp actor_, critic_;
  Eigen::VectorXf log_std_;
  nn::Adam actor_adam_, log_std_adam_, critic_adam_;
  Eigen::VectorXf actor_grads_, log_std_grads_, critic_grads_;
  std::int64_t updates_ = 0;
};

/// \brief Orthogonal initialisation as torch.nn.init.orthogonal_: each Linear weight becomes
/// gain x the Q of a QR decomposition of a Gaussian matrix (signs fixed by R's diagonal), its
/// bias 0; Conv1d layers keep what they had. `gains` holds one gain per Linear layer in order.
void initializeOrthogonal(nn::Mlp& net, const std::vector<double>& gains, core::Rng& rng);

/// \brief Sums of the losses of PPO's minibatch updates, for the training log's means.
struct PpoLossSums {
  double policy_loss = 0.0, value_loss = 0.0, entropy = 0.0, approx_kl = 0.0, clip_fraction = 0.0;
  std::int64_t updates = 0;
  void add(const PpoLossInfo& info);
};

/// \brief PPO's learn step on one batch of rollout data (advantages and returns filled):
/// ppo.epochs passes, each over a fresh permutation of the batch (from the agent's generator) in
/// minibatches of ppo.minibatch_size; it ends early when an update reports target_kl reached.
/// The losses of the updates taken are added to `sums`. Synchronous and asynchronous PPO share
/// it.
void ppoEpochs(PpoAgent& agent, const PpoBatch& batch, const PpoConfig& config, PpoLossSums& sums);

}  // namespace hybridnav::learning
