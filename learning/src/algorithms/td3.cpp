// Td3Agent: construction, acting, the clipped double-Q target and the update.
#include "hybridnav/learning/algorithms/td3.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "hybridnav/core/error.hpp"

namespace hybridnav::learning {

using core::InputError;

namespace {

void requireRange(double value, double lo, double hi, const char* field, const char* range) {
  if (!(value >= lo && value <= hi))
    throw InputError(std::string("td3.") + field + " must be in " + range + ", got " +
                     std::to_string(value));
}

void requireAtLeast(std::int64_t value, std::int64_t lo, const char* field) {
  if (value < lo)
    throw InputError(std::string("td3.") + field + " must be >= " + std::to_string(lo) + ", got " +
                     std::to_string(value));
}

void requireWidths(const std::vector<int>& widths, const char* field) {
  for (int w : widths)
    if (w < 1)
      throw InputError(std::string("td3.") + field + " widths must be >= 1, got " +
                       std::to_string(w));
}

}  // namespace

void Td3Config::validate() const {
  requireWidths(actor_hidden, "actor_hidden");
  requireWidths(critic_hidden, "critic_hidden");
  if (encoder) encoder->validate();
  requireAtLeast(num_critics, 1, "num_critics");
  requireRange(gamma, 0.0, 1.0, "gamma", "[0, 1]");
  if (!(tau > 0.0f && tau <= 1.0f))
    throw InputError("td3.tau must be in (0, 1], got " + std::to_string(tau));
  requireRange(actor_lr, 0.0, 1e3, "actor_lr", "[0, 1000]");
  requireRange(critic_lr, 0.0, 1e3, "critic_lr", "[0, 1000]");
  if (!(adam_beta1 >= 0.0 && adam_beta1 < 1.0))
    throw InputError("td3.adam_beta1 must be in [0, 1), got " + std::to_string(adam_beta1));
  if (!(adam_beta2 >= 0.0 && adam_beta2 < 1.0))
    throw InputError("td3.adam_beta2 must be in [0, 1), got " + std::to_string(adam_beta2));
  if (!(adam_eps > 0.0 && std::isfinite(adam_eps)))
    throw InputError("td3.adam_eps must be finite and > 0, got " + std::to_string(adam_eps));
  requireAtLeast(batch_size, 1, "batch_size");
  requireAtLeast(policy_delay, 1, "policy_delay");
  requireRange(target_noise, 0.0, 1e3, "target_noise", "[0, 1000]");
  requireRange(target_noise_clip, 0.0, 1e3, "target_noise_clip", "[0, 1000]");
  requireRange(exploration_noise, 0.0, 1e3, "exploration_noise", "[0, 1000]");
  requireRange(exploration_noise_final, 0.0, 1e3, "exploration_noise_final", "[0, 1000]");
  requireAtLeast(exploration_decay_steps, 0, "exploration_decay_steps");
  requireAtLeast(buffer_size, 1, "buffer_size");
  requireAtLeast(warmup_steps, 0, "warmup_steps");
  requireAtLeast(train_freq, 1, "train_freq");
  requireAtLeast(gradient_steps, 0, "gradient_steps");
  requireAtLeast(gradient_chunks, 1, "gradient_chunks");
  if (gradient_chunks > batch_size)
    throw InputError("td3.gradient_chunks (" + std::to_string(gradient_chunks) +
                     ") exceeds td3.batch_size (" + std::to_string(batch_size) + ")");
}

Td3Config Td3Config::ddpg() {
  Td3Config c;
  c.num_critics = 1;
  c.target_noise = 0.0f;
  c.target_noise_clip = 0.0f;
  c.policy_delay = 1;
  return c;
}

void clippedDoubleQTarget(const Eigen::RowVectorXf& reward, const Eigen::RowVectorXf& terminated,
                          const Eigen::MatrixXf& next_q, float gamma, Eigen::RowVectorXf& y) {
  if (reward.size() != terminated.size() || next_q.cols() != reward.size() || next_q.rows() < 1)
    throw InputError("td3 target: reward, terminated and next_q columns differ (" +
                     std::to_string(reward.size()) + ", " + std::to_string(terminated.size()) +
                     ", " + std::to_string(next_q.cols()) + ")");
  y = reward.array() + gamma * (1.0f - terminated.array()) * next_q.colwise().minCoeff().array();
}

Td3Agent::Td3Agent(int observation_dim, int action_dim, const Td3Config& config, std::uint64_t seed)
    : config_(config), observation_dim_(observation_dim), action_dim_(action_dim), rng_(seed) {
  config_.validate();
  if (observation_dim < 1 || action_dim < 1)
    throw InputError("td3: observation and action dimensions must be >= 1, got " +
                     std::to_string(observation_dim) + " and " + std::to_string(action_dim));
  const int scan_rows = config_.encoder ? config_.encoder->inputRows() : 0;
  if (scan_rows > observation_dim)
    throw InputError("td3.encoder reads " + std::to_string(scan_rows) +
                     " rows but the observation has " + std::to_string(observation_dim));
  const int extra = observation_dim - scan_rows;  // goal, last action, ... after the scan

  std::vector<nn::Layer> actor_layers;
  std::vector<nn::Layer> critic_layers;
  if (config_.encoder) {
    actor_layers = nn::convEncoderLayers(*config_.encoder, extra);
    critic_layers = nn::convEncoderLayers(*config_.encoder, extra + action_dim);
  }
  for (const nn::Layer& l : nn::mlpLayers(config_.actor_hidden, action_dim, nn::Relu{}, nn::Tanh{}))
    actor_layers.push_back(l);
  for (const nn::Layer& l : nn::mlpLayers(config_.critic_hidden, 1)) critic_layers.push_back(l);

  actor_ = nn::Mlp(observation_dim, actor_layers, rng_);
  for (int k = 0; k < config_.num_critics; ++k)
    critics_.emplace_back(observation_dim + action_dim, critic_layers, rng_);
  actor_target_ = actor_;
  critic_targets_ = critics_;

  const auto adam = [this](double lr) {
    return nn::AdamConfig{lr, config_.adam_beta1, config_.adam_beta2, config_.adam_eps};
  };
  actor_optimizer_ = nn::Adam(actor_.numParams(), adam(config_.actor_lr));
  for (const nn::Mlp& critic : critics_)
    critic_optimizers_.emplace_back(critic.numParams(), adam(config_.critic_lr));
  lanes_.resize(static_cast<std::size_t>(config_.gradient_chunks));
  for (Lane& lane : lanes_) {
    lane.critics.resize(critics_.size());
    lane.critic_targets.resize(critics_.size());
    lane.critic_grads.resize(critics_.size());
    lane.squared_error.resize(critics_.size());
  }
}

Eigen::VectorXf Td3Agent::act(const Eigen::Ref<const Eigen::VectorXf>& obs) {
  return actor_.forward(obs).col(0);
}

Eigen::VectorXf Td3Agent::explore(const Eigen::Ref<const Eigen::VectorXf>& obs, std::int64_t step) {
  Eigen::VectorXf a = act(obs);
  const double sigma = explorationSigma(step);
  for (Eigen::Index i = 0; i < a.size(); ++i)
    a[i] = std::clamp(a[i] + static_cast<float>(sigma * rng_.normal()), -1.0f, 1.0f);
  return a;
}

Eigen::VectorXf Td3Agent::randomAction() {
  Eigen::VectorXf a(action_dim_);
  for (Eigen::Index i = 0; i < a.size(); ++i) a[i] = static_cast<float>(rng_.uniform(-1.0, 1.0));
  return a;
}

float Td3Agent::explorationSigma(std::int64_t step) const {
  if (config_.exploration_decay_steps <= 0) return config_.exploration_noise;
  const double progress = std::clamp(
      static_cast<double>(step) / static_cast<double>(config_.exploration_decay_steps), 0.0, 1.0);
  return static_cast<float>(config_.exploration_noise +
                            progress *
                                (config_.exploration_noise_final - config_.exploration_noise));
}

const Eigen::MatrixXf& Td3Agent::criticInput(Lane& lane,
                                             const Eigen::Ref<const Eigen::MatrixXf>& obs,
                                             const Eigen::Ref<const Eigen::MatrixXf>& action) {
  lane.state_action.resize(observation_dim_ + action_dim_, obs.cols());
  lane.state_action.topRows(observation_dim_) = obs;
  lane.state_action.bottomRows(action_dim_) = action;
  return lane.state_action;
}

void Td3Agent::drawTargetNoise(int n) {
  noise_.resize(action_dim_, n);
  if (config_.target_noise <= 0.0f) return;
  const float clip = config_.target_noise_clip;
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < action_dim_; ++i)
      noise_(i, j) =
          std::clamp(static_cast<float>(config_.target_noise * rng_.normal()), -clip, clip);
}

void Td3Agent::laneTarget(Lane& lane, const Batch& b, Eigen::Index lo, Eigen::Index len) {
  const auto next_obs = b.next_obs.middleCols(lo, len);
  lane.next_action = actor_target_.forward(next_obs, lane.actor_target);
  if (config_.target_noise > 0.0f)
    lane.next_action =
        (lane.next_action + noise_.middleCols(lo, len)).cwiseMax(-1.0f).cwiseMin(1.0f);
  lane.next_q.resize(numCritics(), len);
  for (std::size_t k = 0; k < critic_targets_.size(); ++k)
    lane.next_q.row(static_cast<Eigen::Index>(k)) = critic_targets_[k].forward(
        criticInput(lane, next_obs, lane.next_action), lane.critic_targets[k]);
  clippedDoubleQTarget(b.reward.segment(lo, len), b.terminated.segment(lo, len), lane.next_q,
                       config_.gamma, lane.target);
}

const Eigen::RowVectorXf& Td3Agent::computeTarget(const Batch& b) {
  drawTargetNoise(b.size());
  laneTarget(lanes_.front(), b, 0, b.size());
  target_ = lanes_.front().target;
  return target_;
}

/// Each critic's MSE gradient against the part's target, (2 / n)(q - y) for the whole batch's n.
void Td3Agent::laneCritics(Lane& lane, const Batch& b, Eigen::Index lo, Eigen::Index len, float n) {
  lane.target_sum = lane.target.sum();
  for (std::size_t k = 0; k < critics_.size(); ++k) {
    const Eigen::MatrixXf& q = critics_[k].forward(
        criticInput(lane, b.obs.middleCols(lo, len), b.action.middleCols(lo, len)),
        lane.critics[k]);
    if (k == 0) lane.q_sum = q.sum();
    lane.squared_error[k] = (q - lane.target).squaredNorm();
    lane.dq = (2.0f / n) * (q - lane.target);
    critics_[k].backward(lane.dq, lane.critics[k], lane.critic_grads[k]);
  }
}

/// The actor's gradient of -mean Q1(s, pi(s)) through dQ1/da.
void Td3Agent::laneActor(Lane& lane, const Batch& b, Eigen::Index lo, Eigen::Index len, float n) {
  const auto obs = b.obs.middleCols(lo, len);
  const Eigen::MatrixXf& a = actor_.forward(obs, lane.actor);
  const Eigen::MatrixXf& q = critics_[0].forward(criticInput(lane, obs, a), lane.critics[0]);
  lane.q_sum = q.sum();
  lane.dq.setConstant(1, len, -1.0f / n);
  actor_.backward(critics_[0].inputGradient(lane.dq, lane.critics[0]).bottomRows(action_dim_),
                  lane.actor, lane.actor_grads);
}

Td3UpdateInfo Td3Agent::update(const Batch& b, nn::WorkerPool* pool) {
  const int n = b.size();
  const int parts = static_cast<int>(lanes_.size());
  if (n < parts)
    throw InputError("td3 update: a batch of " + std::to_string(n) + " cannot be split into " +
                     std::to_string(parts) + " gradient chunks");
  const float nf = static_cast<float>(n);
  const auto lo = [&](int c) { return Eigen::Index(c) * n / parts; };
  const auto len = [&](int c) { return lo(c + 1) - lo(c); };
  ++updates_;
  Td3UpdateInfo info;

  // Clipped double-Q target with target-policy smoothing (terminal states do not bootstrap),
  // and each critic's MSE gradient against it, per part of the batch.
  drawTargetNoise(n);
  nn::parallelFor(pool, parts, [&](int c) {
    laneTarget(lanes_[c], b, lo(c), len(c));
    laneCritics(lanes_[c], b, lo(c), len(c), nf);
  });
  float q_sum = 0.0f, target_sum = 0.0f;
  for (const Lane& lane : lanes_) {
    q_sum += lane.q_sum;
    target_sum += lane.target_sum;
  }
  info.mean_q = q_sum / nf;
  info.mean_target = target_sum / nf;
  // Each critic steps with its own Adam state.
  for (std::size_t k = 0; k < critics_.size(); ++k) {
    float squared_error = 0.0f;
    for (const Lane& lane : lanes_) squared_error += lane.squared_error[k];
    info.critic_loss += squared_error / nf / static_cast<float>(critics_.size());
    for (int c = 1; c < parts; ++c) lanes_[0].critic_grads[k] += lanes_[c].critic_grads[k];
    critic_optimizers_[k].step(critics_[k].params(), lanes_[0].critic_grads[k], pool);
  }

  // Delayed policy update: ascend Q1(s, pi(s)) through dQ1/da, then move the targets.
  if (updates_ % config_.policy_delay == 0) {
    nn::parallelFor(pool, parts, [&](int c) { laneActor(lanes_[c], b, lo(c), len(c), nf); });
    float actor_q = 0.0f;
    for (const Lane& lane : lanes_) actor_q += lane.q_sum;
    info.actor_loss = -(actor_q / nf);
    for (int c = 1; c < parts; ++c) lanes_[0].actor_grads += lanes_[c].actor_grads;
    actor_optimizer_.step(actor_.params(), lanes_[0].actor_grads, pool);
    nn::polyak(actor_target_, actor_, config_.tau, pool);
    for (std::size_t k = 0; k < critics_.size(); ++k)
      nn::polyak(critic_targets_[k], critics_[k], config_.tau, pool);
  }
  return info;
}

}  // namespace hybridnav::learning
