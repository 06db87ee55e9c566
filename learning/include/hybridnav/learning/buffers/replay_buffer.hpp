#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "hybridnav/core/random.hpp"

namespace hybridnav::learning {

/// \brief A minibatch of transitions, one per column.
struct Batch {
  Eigen::MatrixXf obs;            ///< observation_dim x n
  Eigen::MatrixXf action;         ///< action_dim x n, in [-1, 1]
  Eigen::RowVectorXf reward;      ///< 1 x n
  Eigen::MatrixXf next_obs;       ///< observation_dim x n
  Eigen::RowVectorXf terminated;  ///< 1 x n: 1 where the episode reached a terminal state
  Eigen::RowVectorXf truncated;   ///< 1 x n: 1 where a time limit cut it (still bootstraps)

  int size() const { return static_cast<int>(obs.cols()); }
  /// \brief Sizes every field for n transitions (no allocation when already that size).
  void resize(int observation_dim, int action_dim, int n);
};

/// \brief Uniform experience replay: preallocated arrays with a ring index (Fujimoto's utils.py).
///
/// Terminated and truncated flags are stored separately: a time limit is not a terminal state,
/// so a truncated transition still bootstraps from its next observation.
class ReplayBuffer {
 public:
  /// \brief Allocates room for `capacity` transitions; throws InputError on a size < 1.
  ReplayBuffer(int observation_dim, int action_dim, std::int64_t capacity);

  /// \brief Stores one transition, overwriting the oldest once full.
  void add(const Eigen::Ref<const Eigen::VectorXf>& obs,
           const Eigen::Ref<const Eigen::VectorXf>& action, float reward,
           const Eigen::Ref<const Eigen::VectorXf>& next_obs, bool terminated, bool truncated);

  /// \brief Fills `out` with n transitions drawn uniformly with replacement (needs size() >= 1).
  void sample(int n, core::Rng& rng, Batch& out) const;
  Batch sample(int n, core::Rng& rng) const;

  std::int64_t size() const { return size_; }
  std::int64_t capacity() const { return capacity_; }
  int observationDim() const { return observation_dim_; }
  int actionDim() const { return action_dim_; }
  /// \brief Ring index where the next transition goes.
  std::int64_t position() const { return next_; }

  /// \brief Copies the transition in storage slot i (0 <= i < size()) into column j of out.
  void copyTo(std::int64_t i, Batch& out, int j) const;

  /// \brief Replaces the whole contents (e.g. from a checkpoint): arrays with capacity() columns
  /// (flags capacity() entries), `size` stored transitions and the ring `position`. Throws
  /// InputError when a shape or the size/position pair does not fit this buffer.
  void restore(Eigen::MatrixXf obs, Eigen::MatrixXf action, Eigen::RowVectorXf reward,
               Eigen::MatrixXf next_obs, std::vector<std::uint8_t> terminated,
               std::vector<std::uint8_t> truncated, std::int64_t size, std::int64_t position);

  // Raw storage, one transition per column, for checkpoints.
  const Eigen::MatrixXf& observations() const { return obs_; }
  const Eigen::MatrixXf& actions() const { return action_; }
  const Eigen::RowVectorXf& rewards() const { return reward_; }
  const Eigen::MatrixXf& nextObservations() const { return next_obs_; }
  const std::vector<std::uint8_t>& terminatedFlags() const { return terminated_; }
  const std::vector<std::uint8_t>& truncatedFlags() const { return truncated_; }

 private:
  int observation_dim_;
  int action_dim_;
  std::int64_t capacity_;
  std::int64_t size_ = 0;
  std::int64_t next_ = 0;
  Eigen::MatrixXf obs_;
  Eigen::MatrixXf action_;
  Eigen::RowVectorXf reward_;
  Eigen::MatrixXf next_obs_;
  std::vector<std::uint8_t> terminated_;
  std::vector<std::uint8_t> truncated_;
};

}  // namespace hybridnav::learning
