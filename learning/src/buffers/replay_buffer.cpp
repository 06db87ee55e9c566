// Replay ring buffer and minibatch sampling.
#include "hybridnav/learning/buffers/replay_buffer.hpp"

#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/limits.hpp"

namespace hybridnav::learning {

using core::InputError;

void Batch::resize(int observation_dim, int action_dim, int n) {
  obs.resize(observation_dim, n);
  action.resize(action_dim, n);
  reward.resize(n);
  next_obs.resize(observation_dim, n);
  terminated.resize(n);
  truncated.resize(n);
}

ReplayBuffer::ReplayBuffer(int observation_dim, int action_dim, std::int64_t capacity)
    : observation_dim_(observation_dim), action_dim_(action_dim), capacity_(capacity) {
  if (observation_dim < 1 || action_dim < 1 || capacity < 1)
    throw InputError("replay buffer: observation_dim, action_dim and capacity must be >= 1, got " +
                     std::to_string(observation_dim) + ", " + std::to_string(action_dim) + ", " +
                     std::to_string(capacity));
  const double row_bytes = 4.0 * (2.0 * observation_dim + action_dim + 1) + 2.0;
  if (static_cast<double>(capacity) * row_bytes > static_cast<double>(kMaxReplayBytes))
    throw InputError("replay buffer: capacity " + std::to_string(capacity) + " of " +
                     std::to_string(static_cast<std::int64_t>(row_bytes)) +
                     "-byte transitions exceeds the limit of " +
                     std::to_string(kMaxReplayBytes >> 30) + " GiB");
  obs_.resize(observation_dim, capacity);
  action_.resize(action_dim, capacity);
  reward_.resize(capacity);
  next_obs_.resize(observation_dim, capacity);
  terminated_.resize(static_cast<std::size_t>(capacity));
  truncated_.resize(static_cast<std::size_t>(capacity));
}

void ReplayBuffer::add(const Eigen::Ref<const Eigen::VectorXf>& obs,
                       const Eigen::Ref<const Eigen::VectorXf>& action, float reward,
                       const Eigen::Ref<const Eigen::VectorXf>& next_obs, bool terminated,
                       bool truncated) {
  if (obs.size() != observation_dim_ || next_obs.size() != observation_dim_ ||
      action.size() != action_dim_)
    throw InputError("replay buffer: transition sizes (" + std::to_string(obs.size()) + ", " +
                     std::to_string(action.size()) + ", " + std::to_string(next_obs.size()) +
                     ") do not match (" + std::to_string(observation_dim_) + ", " +
                     std::to_string(action_dim_) + ", " + std::to_string(observation_dim_) + ")");
  obs_.col(next_) = obs;
  action_.col(next_) = action;
  reward_[next_] = reward;
  next_obs_.col(next_) = next_obs;
  terminated_[static_cast<std::size_t>(next_)] = terminated ? 1 : 0;
  truncated_[static_cast<std::size_t>(next_)] = truncated ? 1 : 0;
  next_ = (next_ + 1) % capacity_;
  if (size_ < capacity_) ++size_;
}

void ReplayBuffer::copyTo(std::int64_t i, Batch& out, int j) const {
  out.obs.col(j) = obs_.col(i);
  out.action.col(j) = action_.col(i);
  out.reward[j] = reward_[i];
  out.next_obs.col(j) = next_obs_.col(i);
  out.terminated[j] = terminated_[static_cast<std::size_t>(i)];
  out.truncated[j] = truncated_[static_cast<std::size_t>(i)];
}

void ReplayBuffer::sample(int n, core::Rng& rng, Batch& out) const {
  if (size_ < 1 || n < 1)
    throw InputError("replay buffer: cannot sample " + std::to_string(n) + " from " +
                     std::to_string(size_) + " stored transitions");
  out.resize(observation_dim_, action_dim_, n);
  for (int j = 0; j < n; ++j)
    copyTo(static_cast<std::int64_t>(rng.uniformIndex(static_cast<std::uint64_t>(size_))), out, j);
}

void ReplayBuffer::restore(Eigen::MatrixXf obs, Eigen::MatrixXf action, Eigen::RowVectorXf reward,
                           Eigen::MatrixXf next_obs, std::vector<std::uint8_t> terminated,
                           std::vector<std::uint8_t> truncated, std::int64_t size,
                           std::int64_t position) {
  const auto cap = static_cast<std::size_t>(capacity_);
  const bool shapes = obs.rows() == observation_dim_ && obs.cols() == capacity_ &&
                      next_obs.rows() == observation_dim_ && next_obs.cols() == capacity_ &&
                      action.rows() == action_dim_ && action.cols() == capacity_ &&
                      reward.size() == capacity_ && terminated.size() == cap &&
                      truncated.size() == cap;
  if (!shapes)
    throw InputError("replay buffer restore: arrays must be " + std::to_string(observation_dim_) +
                     " / " + std::to_string(action_dim_) + " rows by capacity " +
                     std::to_string(capacity_) + " columns");
  const bool filled = size >= 0 && size <= capacity_ && position >= 0 && position < capacity_ &&
                      (size == capacity_ || position == size);
  if (!filled)
    throw InputError("replay buffer restore: size " + std::to_string(size) + " and position " +
                     std::to_string(position) + " do not fit capacity " +
                     std::to_string(capacity_));
  obs_ = std::move(obs);
  action_ = std::move(action);
  reward_ = std::move(reward);
  next_obs_ = std::move(next_obs);
  terminated_ = std::move(terminated);
  truncated_ = std::move(truncated);
  size_ = size;
  next_ = position;
}

Batch ReplayBuffer::sample(int n, core::Rng& rng) const {
  Batch batch;
  sample(n, rng, batch);
  return batch;
}

}  // namespace hybridnav::learning
