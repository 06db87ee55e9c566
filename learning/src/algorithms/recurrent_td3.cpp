// RecurrentTd3Agent: construction, acting with a carried state, and the sequence update.
#include "hybridnav/learning/algorithms/recurrent_td3.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/limits.hpp"

namespace hybridnav::learning {

using core::InputError;

namespace {

void requireRange(double value, double lo, double hi, const char* field, const char* range) {
  if (!(value >= lo && value <= hi))
    throw InputError(std::string("recurrent_td3.") + field + " must be in " + range + ", got " +
                     std::to_string(value));
}

void requireAtLeast(std::int64_t value, std::int64_t lo, const char* field) {
  if (value < lo)
    throw InputError(std::string("recurrent_td3.") + field + " must be >= " + std::to_string(lo) +
                     ", got " + std::to_string(value));
}

void requireWidths(const std::vector<int>& widths, const char* field) {
  for (int w : widths)
    if (w < 1 || w > nn::kMaxLayerWidth)
      throw InputError(std::string("recurrent_td3.") + field + " widths must be in [1, " +
                       std::to_string(nn::kMaxLayerWidth) + "], got " + std::to_string(w));
}

}  // namespace

void RecurrentTd3Config::validate() const {
  requireRange(recurrent_hidden, 1, nn::kMaxLayerWidth, "recurrent_hidden", "[1, 16384]");
  requireAtLeast(recurrent_rows, 0, "recurrent_rows");
  requireWidths(actor_hidden, "actor_hidden");
  requireWidths(critic_hidden, "critic_hidden");
  requireRange(num_critics, 1, kMaxCritics, "num_critics", "[1, 16]");
  requireRange(gamma, 0.0, 1.0, "gamma", "[0, 1]");
  if (!(tau > 0.0f && tau <= 1.0f))
    throw InputError("recurrent_td3.tau must be in (0, 1], got " + std::to_string(tau));
  requireRange(actor_lr, 0.0, 1e3, "actor_lr", "[0, 1000]");
  requireRange(critic_lr, 0.0, 1e3, "critic_lr", "[0, 1000]");
  if (!(adam_beta1 >= 0.0 && adam_beta1 < 1.0))
    throw InputError("recurrent_td3.adam_beta1 must be in [0, 1), got " +
                     std::to_string(adam_beta1));
  if (!(adam_beta2 >= 0.0 && adam_beta2 < 1.0))
    throw InputError("recurrent_td3.adam_beta2 must be in [0, 1), got " +
                     std::to_string(adam_beta2));
  if (!(adam_eps > 0.0 && std::isfinite(adam_eps)))
    throw InputError("recurrent_td3.adam_eps must be finite and > 0, got " +
                     std::to_string(adam_eps));
  requireAtLeast(batch_size, 1, "batch_size");
  requireAtLeast(burn_in, 0, "burn_in");
  requireAtLeast(train_length, 1, "train_length");
  requireAtLeast(policy_delay, 1, "policy_delay");
  requireRange(target_noise, 0.0, 1e3, "target_noise", "[0, 1000]");
  requireRange(target_noise_clip, 0.0, 1e3, "target_noise_clip", "[0, 1000]");
  requireRange(exploration_noise, 0.0, 1e3, "exploration_noise", "[0, 1000]");
  requireAtLeast(buffer_size, 1, "buffer_size");
  requireAtLeast(warmup_steps, 0, "warmup_steps");
  requireAtLeast(train_freq, 1, "train_freq");
  requireAtLeast(gradient_steps, 0, "gradient_steps");
}

RecurrentTd3Agent::RecurrentTd3Agent(int observation_dim, int action_dim,
                                     const RecurrentTd3Config& config, std::uint64_t seed)
    : config_(config), observation_dim_(observation_dim), action_dim_(action_dim), rng_(seed) {
  config_.validate();
  if (observation_dim < 1 || action_dim < 1)
    throw InputError("recurrent_td3: observation and action dimensions must be >= 1, got " +
                     std::to_string(observation_dim) + " and " + std::to_string(action_dim));
  if (config_.recurrent_rows > observation_dim)
    throw InputError("recurrent_td3.recurrent_rows (" + std::to_string(config_.recurrent_rows) +
                     ") exceeds the observation's " + std::to_string(observation_dim) + " rows");
  const nn::RecurrentEncoder encoder{
      config_.cell, config_.recurrent_hidden,
      config_.recurrent_rows == 0 ? observation_dim : config_.recurrent_rows};
  actor_ = nn::RecurrentMlp(observation_dim, encoder,
                            nn::mlpLayers(config_.actor_hidden, action_dim, nn::Relu{}, nn::Tanh{}),
                            rng_);
  for (int k = 0; k < config_.num_critics; ++k)
    critics_.emplace_back(observation_dim + action_dim, encoder,
                          nn::mlpLayers(config_.critic_hidden, 1), rng_);
  actor_target_ = actor_;
  critic_targets_ = critics_;
  const auto adam = [this](double lr) {
    return nn::AdamConfig{lr, config_.adam_beta1, config_.adam_beta2, config_.adam_eps};
  };
  actor_optimizer_ = nn::RecurrentMlpAdam(actor_, adam(config_.actor_lr));
  for (const nn::RecurrentMlp& critic : critics_)
    critic_optimizers_.emplace_back(critic, adam(config_.critic_lr));
}

Eigen::VectorXf RecurrentTd3Agent::act(const Eigen::Ref<const Eigen::VectorXf>& obs, State& state) {
  return actor_.act(obs, state).col(0);
}

Eigen::VectorXf RecurrentTd3Agent::explore(const Eigen::Ref<const Eigen::VectorXf>& obs,
                                           State& state) {
  Eigen::VectorXf a = act(obs, state);
  for (Eigen::Index i = 0; i < a.size(); ++i)
    a[i] = std::clamp(a[i] + static_cast<float>(config_.exploration_noise * rng_.normal()), -1.0f,
                      1.0f);
  return a;
}

Eigen::VectorXf RecurrentTd3Agent::randomAction() {
  Eigen::VectorXf a(action_dim_);
  for (Eigen::Index i = 0; i < a.size(); ++i) a[i] = static_cast<float>(rng_.uniform(-1.0, 1.0));
  return a;
}

void RecurrentTd3Agent::checkBatch(const SequenceBatch& b) const {
  const Eigen::Index cols = Eigen::Index(b.steps()) * b.batch();
  const bool ok = b.batch() >= 1 && b.burn_in >= 0 && b.burn_in < b.steps() &&
                  b.obs.rows() == observation_dim_ && b.obs.cols() == cols + b.batch() &&
                  b.action.rows() == action_dim_ && b.action.cols() == cols &&
                  b.observed.size() == cols + b.batch() && b.mask.size() == cols &&
                  b.reward.size() == cols && b.terminated.size() == cols;
  if (!ok)
    throw InputError("recurrent_td3 update: the sequence batch does not fit observations of " +
                     std::to_string(observation_dim_) + " rows and actions of " +
                     std::to_string(action_dim_) + " (batch " + std::to_string(b.batch()) +
                     ", steps " + std::to_string(b.steps()) + ", burn-in " +
                     std::to_string(b.burn_in) + ")");
}

/// [obs; a] for a critic: the actions in the columns after the first `burn_in_cols`, zeros
/// before (a critic's head never sees burn-in steps, its recurrent layer never the action).
const Eigen::MatrixXf& RecurrentTd3Agent::criticInput(
    const Eigen::Ref<const Eigen::MatrixXf>& obs,
    const Eigen::Ref<const Eigen::MatrixXf>& trained_actions, Eigen::Index burn_in_cols) {
  critic_input_.resize(observation_dim_ + action_dim_, obs.cols());
  critic_input_.topRows(observation_dim_) = obs;
  critic_input_.bottomRows(action_dim_).leftCols(burn_in_cols).setZero();
  critic_input_.bottomRows(action_dim_).rightCols(trained_actions.cols()) = trained_actions;
  return critic_input_;
}

/// target_ = r + gamma (1 - terminated) min_k Q'_k(h'_{t+1}, clip(pi'(h'_{t+1}) + noise)) for
/// the trained steps t; the target networks run over all steps + 1 observations, burnt in on
/// the first burn_in + 1, so that their outputs are those of the next states.
void RecurrentTd3Agent::computeTargets(const SequenceBatch& b) {
  const int n = b.batch(), next = b.burn_in + 1;
  const Eigen::Index burn_cols = Eigen::Index(next) * n;
  next_action_ = actor_target_.forward(b.obs, n, next, target_ws_, nullptr, &b.observed);
  if (config_.target_noise > 0.0f) {
    const float clip = config_.target_noise_clip;
    for (Eigen::Index j = 0; j < next_action_.cols(); ++j)
      for (Eigen::Index i = 0; i < action_dim_; ++i) {
        const float noise =
            std::clamp(static_cast<float>(config_.target_noise * rng_.normal()), -clip, clip);
        next_action_(i, j) = std::clamp(next_action_(i, j) + noise, -1.0f, 1.0f);
      }
  }
  next_q_.resize(numCritics(), next_action_.cols());
  for (std::size_t k = 0; k < critic_targets_.size(); ++k)
    next_q_.row(static_cast<Eigen::Index>(k)) = critic_targets_[k].forward(
        criticInput(b.obs, next_action_, burn_cols), n, next, target_ws_, nullptr, &b.observed);
  const Eigen::Index trained = next_action_.cols();
  clippedDoubleQTarget(b.reward.rightCols(trained), b.terminated.rightCols(trained), next_q_,
                       config_.gamma, target_);
}

/// One Adam step of critic k on its MSE against target_ over the real trained steps.
void RecurrentTd3Agent::criticStep(std::size_t k, const SequenceBatch& b, Td3UpdateInfo& info) {
  const int n = b.batch();
  const auto obs = b.obs.leftCols(Eigen::Index(b.steps()) * n);
  const Eigen::MatrixXf& q = critics_[k].forward(
      criticInput(obs, b.action.rightCols(target_.size()), Eigen::Index(b.burn_in) * n), n,
      b.burn_in, critic_ws_, nullptr, &observed_);
  dq_ = ((q - target_).array() * mask_.array()).matrix();
  info.critic_loss += dq_.squaredNorm() / count_ / static_cast<float>(critics_.size());
  if (k == 0) info.mean_q = q.cwiseProduct(mask_).sum() / count_;
  dq_ *= 2.0f / count_;
  critics_[k].backward(dq_, critic_ws_, grads_);
  critic_optimizers_[k].step(critics_[k], grads_);
}

/// One Adam step of the actor on -mean Q1(h, pi(h)) over the real trained steps, through dQ1/da;
/// returns that loss.
float RecurrentTd3Agent::actorStep(const SequenceBatch& b) {
  const int n = b.batch();
  const auto obs = b.obs.leftCols(Eigen::Index(b.steps()) * n);
  const Eigen::MatrixXf& a = actor_.forward(obs, n, b.burn_in, actor_ws_, nullptr, &observed_);
  const Eigen::MatrixXf& q = critics_[0].forward(criticInput(obs, a, Eigen::Index(b.burn_in) * n),
                                                 n, b.burn_in, critic_ws_, nullptr, &observed_);
  const float loss = -q.cwiseProduct(mask_).sum() / count_;
  dq_ = -mask_ / count_;
  actor_.backward(critics_[0].passthroughGradient(dq_, critic_ws_).bottomRows(action_dim_),
                  actor_ws_, grads_);
  actor_optimizer_.step(actor_, grads_);
  return loss;
}

Td3UpdateInfo RecurrentTd3Agent::update(const SequenceBatch& b) {
  checkBatch(b);
  ++updates_;
  const Eigen::Index trained = Eigen::Index(b.steps() - b.burn_in) * b.batch();
  observed_ = b.observed.leftCols(Eigen::Index(b.steps()) * b.batch());
  mask_ = b.mask.rightCols(trained);
  count_ = std::max(mask_.sum(), 1.0f);
  Td3UpdateInfo info;

  // Clipped double-Q targets with target-policy smoothing over the next states.
  computeTargets(b);
  info.mean_target = target_.cwiseProduct(mask_).sum() / count_;
  // Each critic's step on its masked MSE, with its own Adam state; burn-in steps get no gradient.
  for (std::size_t k = 0; k < critics_.size(); ++k) criticStep(k, b, info);

  // Delayed policy update: ascend Q1(h, pi(h)) through dQ1/da, then move the targets.
  if (updates_ % config_.policy_delay == 0) {
    info.actor_loss = actorStep(b);
    nn::polyak(actor_target_, actor_, config_.tau);
    for (std::size_t k = 0; k < critics_.size(); ++k)
      nn::polyak(critic_targets_[k], critics_[k], config_.tau);
  }
  return info;
}

}  // namespace hybridnav::learning
