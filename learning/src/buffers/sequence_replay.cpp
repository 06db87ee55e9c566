// Sequence replay: a transition ring with episode positions, sampled as padded windows.
#include "hybridnav/learning/buffers/sequence_replay.hpp"

#include <algorithm>
#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/limits.hpp"

namespace hybridnav::learning {

using core::InputError;

void SequenceBatch::reset(int observation_dim, int action_dim, int steps, int batch) {
  batch_ = batch;
  steps_ = steps;
  const Eigen::Index n = Eigen::Index(steps) * batch;
  obs.setZero(observation_dim, n + batch);
  observed.setZero(n + batch);
  action.setZero(action_dim, n);
  reward.setZero(n);
  terminated.setZero(n);
  truncated.setZero(n);
  mask.setZero(n);
}

SequenceReplay::SequenceReplay(int observation_dim, int action_dim, std::int64_t capacity)
    : observation_dim_(observation_dim), action_dim_(action_dim), capacity_(capacity) {
  if (observation_dim < 1 || action_dim < 1 || capacity < 1)
    throw InputError(
        "sequence replay: observation_dim, action_dim and capacity must be >= 1, got " +
        std::to_string(observation_dim) + ", " + std::to_string(action_dim) + ", " +
        std::to_string(capacity));
  const double row_bytes = 4.0 * (2.0 * observation_dim + action_dim + 1) + 2.0 + 8.0;
  if (static_cast<double>(capacity) * row_bytes > static_cast<double>(kMaxReplayBytes))
    throw InputError("sequence replay: capacity " + std::to_string(capacity) + " of " +
                     std::to_string(static_cast<std::int64_t>(row_bytes)) +
                     "-byte transitions exceeds the limit of " +
                     std::to_string(kMaxReplayBytes >> 30) + " GiB");
  obs_.resize(observation_dim, capacity);
  action_.resize(action_dim, capacity);
  reward_.resize(capacity);
  next_obs_.resize(observation_dim, capacity);
  terminated_.resize(static_cast<std::size_t>(capacity));
  truncated_.resize(static_cast<std::size_t>(capacity));
  episode_step_.resize(static_cast<std::size_t>(capacity));
}

bool SequenceReplay::ended(std::int64_t slot) const {
  const auto i = static_cast<std::size_t>(slot);
  return terminated_[i] != 0 || truncated_[i] != 0;
}

void SequenceReplay::add(const Eigen::Ref<const Eigen::VectorXf>& obs,
                         const Eigen::Ref<const Eigen::VectorXf>& action, float reward,
                         const Eigen::Ref<const Eigen::VectorXf>& next_obs, bool terminated,
                         bool truncated) {
  if (obs.size() != observation_dim_ || next_obs.size() != observation_dim_ ||
      action.size() != action_dim_)
    throw InputError("sequence replay: transition sizes (" + std::to_string(obs.size()) + ", " +
                     std::to_string(action.size()) + ", " + std::to_string(next_obs.size()) +
                     ") do not match (" + std::to_string(observation_dim_) + ", " +
                     std::to_string(action_dim_) + ", " + std::to_string(observation_dim_) + ")");
  const std::int64_t previous = (next_ + capacity_ - 1) % capacity_;
  const std::int64_t step =
      size_ == 0 || ended(previous) ? 0 : episode_step_[static_cast<std::size_t>(previous)] + 1;
  const auto i = static_cast<std::size_t>(next_);
  obs_.col(next_) = obs;
  action_.col(next_) = action;
  reward_[next_] = reward;
  next_obs_.col(next_) = next_obs;
  terminated_[i] = terminated ? 1 : 0;
  truncated_[i] = truncated ? 1 : 0;
  episode_step_[i] = step;
  next_ = (next_ + 1) % capacity_;
  if (size_ < capacity_) ++size_;
}

void SequenceReplay::sample(int batch, int burn_in, int train_length, core::Rng& rng,
                            SequenceBatch& out) const {
  if (size_ < 1 || batch < 1)
    throw InputError("sequence replay: cannot sample " + std::to_string(batch) +
                     " sequences from " + std::to_string(size_) + " stored transitions");
  if (burn_in < 0 || train_length < 1)
    throw InputError("sequence replay: burn-in must be >= 0 and the train length >= 1, got " +
                     std::to_string(burn_in) + " and " + std::to_string(train_length));
  out.reset(observation_dim_, action_dim_, burn_in + train_length, batch);
  out.burn_in = burn_in;
  const std::int64_t oldest = size_ < capacity_ ? 0 : next_;
  for (int b = 0; b < batch; ++b) {
    const auto draw = static_cast<std::int64_t>(rng.uniformIndex(std::uint64_t(size_)));
    copySequence((oldest + draw) % capacity_, burn_in, train_length, b, out);
  }
}

/// Sequence b of `out` around the first trained transition in slot u.
void SequenceReplay::copySequence(std::int64_t u, int burn_in, int train_length, int b,
                                  SequenceBatch& out) const {
  const std::int64_t oldest = size_ < capacity_ ? 0 : next_;
  const std::int64_t age = (u - oldest + capacity_) % capacity_;  // stored transitions before u
  const std::int64_t back =
      std::min({std::int64_t{burn_in}, episode_step_[static_cast<std::size_t>(u)], age});
  std::int64_t len = 0;  // transitions from u on, up to the episode's end or the newest
  for (std::int64_t slot = u; len < train_length;) {
    ++len;
    if (ended(slot) || age + len >= size_) break;
    slot = (slot + 1) % capacity_;
  }
  const std::int64_t first = (u - back + capacity_) % capacity_;
  const std::int64_t pad = burn_in - back;
  const Eigen::Index batch = out.batch();
  std::int64_t slot = first;
  for (std::int64_t j = 0; j < back + len; ++j, slot = (slot + 1) % capacity_) {
    const Eigen::Index col = (pad + j) * batch + b;
    const auto i = static_cast<std::size_t>(slot);
    out.obs.col(col) = obs_.col(slot);
    out.observed[col] = 1.0f;
    out.action.col(col) = action_.col(slot);
    out.reward[col] = reward_[slot];
    out.terminated[col] = terminated_[i];
    out.truncated[col] = truncated_[i];
    out.mask[col] = 1.0f;
  }
  const Eigen::Index after = (pad + back + len) * batch + b;
  out.obs.col(after) = next_obs_.col((first + back + len - 1) % capacity_);
  out.observed[after] = 1.0f;
}

}  // namespace hybridnav::learning
