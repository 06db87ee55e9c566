#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "hybridnav/core/random.hpp"

namespace hybridnav::learning {

/// \brief A minibatch of transition sequences in BasicRecurrent's step-major layout: window
/// position p of sequence b is column p * batch() + b.
///
/// A window has steps() = burn_in + train_length positions. Position burn_in always holds a
/// real transition (the one sampled); the real transitions of a sequence are contiguous and
/// belong to one episode, and the positions before and after them are padding (zeros, mask 0).
/// `obs` has one position more than the transitions: the position after a sequence's last real
/// transition holds that transition's next observation, so that o'_p = obs at p + 1 for every
/// real p, and a network run over all steps() + 1 positions of `obs` evaluates the next states.
struct SequenceBatch {
  int burn_in = 0;                ///< leading positions that only warm up the recurrent state
  Eigen::MatrixXf obs;            ///< observation_dim x ((steps + 1) * batch)
  Eigen::RowVectorXf observed;    ///< 1 x ((steps + 1) * batch): 1 where obs is real, else 0
  Eigen::MatrixXf action;         ///< action_dim x (steps * batch), in [-1, 1]
  Eigen::RowVectorXf reward;      ///< 1 x (steps * batch)
  Eigen::RowVectorXf terminated;  ///< 1 x (steps * batch): 1 where a terminal state was reached
  Eigen::RowVectorXf truncated;   ///< 1 x (steps * batch): 1 where a time limit cut the episode
  Eigen::RowVectorXf mask;        ///< 1 x (steps * batch): 1 for a real transition, 0 padding

  int batch() const { return batch_; }
  /// \brief Window positions: burn_in + train_length.
  int steps() const { return steps_; }
  /// \brief Sizes every field (no allocation when already that size) and zeroes it.
  void reset(int observation_dim, int action_dim, int steps, int batch);

 private:
  int batch_ = 0;
  int steps_ = 0;
};

/// \brief Replay of whole transition sequences for recurrent agents: preallocated arrays with a
/// ring index, like ReplayBuffer, plus each transition's position in its episode.
///
/// Transitions arrive as one stream in time order: a transition continues the episode of the
/// previous one unless that one was terminated or truncated (stored separately: a time limit is
/// not a terminal state). Sampling follows R2D2 (Kapturowski et al. 2019) with a zero initial
/// state: each sequence picks its first trained transition u uniformly among the stored ones,
/// and the burn_in positions before it hold the up to burn_in transitions of u's episode that
/// precede u. When the episode started less than burn_in transitions before u, the window is
/// padded at the front; padding steps hold the recurrent state, so a network started from the
/// zero state meets the episode's first transition in the zero state, as at deployment. The
/// train_length positions from u on hold u's episode until it ends (or the newest transition),
/// padded at the back. Sequences never cross an episode boundary and never reach back past the
/// oldest stored transition (the one episode the ring has partly overwritten starts its
/// sequences there from the zero state).
class SequenceReplay {
 public:
  /// \brief Allocates room for `capacity` transitions; throws InputError on a size < 1.
  SequenceReplay(int observation_dim, int action_dim, std::int64_t capacity);

  /// \brief Stores one transition, overwriting the oldest once full.
  void add(const Eigen::Ref<const Eigen::VectorXf>& obs,
           const Eigen::Ref<const Eigen::VectorXf>& action, float reward,
           const Eigen::Ref<const Eigen::VectorXf>& next_obs, bool terminated, bool truncated);

  /// \brief Fills `out` with `batch` sequences of burn_in + train_length positions drawn with
  /// replacement (needs size() >= 1, burn_in >= 0, train_length >= 1).
  void sample(int batch, int burn_in, int train_length, core::Rng& rng, SequenceBatch& out) const;

  std::int64_t size() const { return size_; }
  std::int64_t capacity() const { return capacity_; }
  int observationDim() const { return observation_dim_; }
  int actionDim() const { return action_dim_; }
  /// \brief Ring index where the next transition goes.
  std::int64_t position() const { return next_; }
  /// \brief Position of the transition in storage slot i in its episode (0: the first).
  std::int64_t episodeStep(std::int64_t i) const { return episode_step_[std::size_t(i)]; }

 private:
  bool ended(std::int64_t slot) const;
  void copySequence(std::int64_t u, int burn_in, int train_length, int b, SequenceBatch& out) const;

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
  std::vector<std::int64_t> episode_step_;
};

}  // namespace hybridnav::learning
