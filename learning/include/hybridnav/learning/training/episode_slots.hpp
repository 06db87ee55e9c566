#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "hybridnav/core/random.hpp"
#include "hybridnav/learning/buffers/rollouts.hpp"
#include "hybridnav/learning/training/evaluation.hpp"

namespace hybridnav::nn {
class SafeTensors;
}

namespace hybridnav::learning {

/// \brief A training episode that ended: its return and how.
struct FinishedEpisode {
  double episode_return = 0.0;
  EpisodeOutcome outcome = EpisodeOutcome::Other;
};

/// \brief The last `capacity` finished training episodes, for running statistics.
class EpisodeWindow {
 public:
  explicit EpisodeWindow(int capacity) : capacity_(capacity) {}
  void push(const FinishedEpisode& e);
  /// \brief Replaces the contents (a checkpoint's), keeping the last `capacity`.
  void assign(std::deque<FinishedEpisode> episodes);
  const std::deque<FinishedEpisode>& episodes() const { return window_; }
  bool empty() const { return window_.empty(); }
  /// \brief Mean return and the rates of successes, collisions and timeouts (0 when empty).
  struct Stats {
    double mean_return = 0.0, success_rate = 0.0, collision_rate = 0.0, timeout_rate = 0.0;
  };
  Stats stats() const;

 private:
  int capacity_;
  std::deque<FinishedEpisode> window_;
};

/// \brief The learner's record of every rollout slot's current episode: seed, persistent
/// state before the reset, actions so far, return and observation. It draws each slot's
/// training seeds (below kFirstHeldOutSeed) from the slot's own stream, tells the slots which
/// seed to reset with, and holds exactly what a checkpoint needs to rebuild every episode on
/// resume (restore the state, reset with the seed, replay the actions).
class EpisodeSlots {
 public:
  /// \brief One seed stream per slot; rollouts.slots() must equal streams.size().
  EpisodeSlots(Rollouts& rollouts, std::vector<core::Rng> streams);

  int size() const { return static_cast<int>(slots_.size()); }
  /// \brief Starts every slot on a fresh episode with its stream's next seed.
  void startFresh();
  /// \brief The current observation of slot e.
  const Eigen::VectorXf& obs(int e) const { return slots_[static_cast<std::size_t>(e)].obs; }
  /// \brief The request for slot e: `action`, and the seed its next episode will get.
  SlotRequest request(int e, Eigen::VectorXf action) const;
  /// \brief Records slot e's reply to `request`; returns the episode when it ended (then
  /// obs(e) is the next episode's first observation).
  std::optional<FinishedEpisode> book(int e, const SlotRequest& request, SlotReply& reply);

  /// \brief Adds every slot's record to a checkpoint (slot 0 under the one-environment names:
  /// rng.episodes, trainer.episode_seed, ...).
  void save(nn::SafeTensors& st) const;
  /// \brief Reads the records of a checkpoint written by save() for as many slots and rebuilds
  /// every episode in the rollouts; InputError (naming the file) when the count differs or a
  /// replay does not give the saved observation.
  void restore(const nn::SafeTensors& st, int observation_dim, int action_dim);

 private:
  struct Slot {
    core::Rng episode_rng;
    std::uint64_t seed = 0;
    std::string env_state;
    std::vector<float> actions;
    double episode_return = 0.0;
    Eigen::VectorXf obs;
  };
  void start(const std::vector<SlotStart>& starts);

  Rollouts* rollouts_;
  std::vector<Slot> slots_;
};

}  // namespace hybridnav::learning
