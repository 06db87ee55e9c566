#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "hybridnav/core/error.hpp"

namespace hybridnav::learning {

/// \brief Seeds from here on are held out for evaluation: training episodes never use them.
inline constexpr std::uint64_t kFirstHeldOutSeed = 1'000'000'000;

/// \brief Result of one environment step (the gymnasium step tuple without info).
struct StepResult {
  Eigen::VectorXf obs;      ///< observation after the step
  double reward = 0.0;      ///< reward of the step
  bool terminated = false;  ///< a terminal state was reached: no bootstrapping past it
  bool truncated = false;   ///< a time limit ended the episode: the state is not terminal
  // Episode outcome for navigation statistics (set on the last step of an episode).
  bool success = false;    ///< the goal was reached
  bool collision = false;  ///< the episode ended in a collision
};

/// \brief A gymnasium-like episodic environment with actions in [-1, 1]^actionDim().
class Environment {
 public:
  virtual ~Environment() = default;
  virtual int observationDim() const = 0;
  virtual int actionDim() const = 0;
  /// \brief Starts an episode; the same seed gives the same initial state.
  virtual Eigen::VectorXf reset(std::uint64_t seed) = 0;
  /// \brief Applies an action in [-1, 1]^n (the environment maps it to its own units).
  virtual StepResult step(const Eigen::Ref<const Eigen::VectorXf>& action) = 0;

  /// \brief Fixed tasks the environment can be held to (0: none; see selectTask).
  virtual int tasks() const { return 0; }
  /// \brief A short name of task `task` (for tables).
  virtual std::string taskName(int task) const { return "task " + std::to_string(task); }
  /// \brief Holds every following episode to task `task` in [0, tasks()), or -1 for a draw
  /// per episode (the default accepts only -1).
  virtual void selectTask(int task) {
    if (task != -1)
      throw core::InputError("environment has no tasks to select, got task " +
                             std::to_string(task));
  }

  /// \brief State that carries over from one episode to the next (a curriculum stage, running
  /// success statistics), as bytes for training checkpoints; empty (the default) when
  /// reset(seed) alone determines an episode.
  ///
  /// Checkpoints resume exactly when an environment is a deterministic function of this state,
  /// the reset seed and the actions since: the trainer saves this state before each training
  /// reset, and on resume restores it, resets with the same seed and replays the episode's
  /// actions (checking that the observation comes out identical).
  virtual std::string persistentState() const { return {}; }
  /// \brief Restores what persistentState() returned; the default accepts only "".
  virtual void restorePersistentState(const std::string& state) {
    if (!state.empty())
      throw core::InputError("environment keeps no persistent state, but " +
                             std::to_string(state.size()) + " bytes were given");
  }
};

}  // namespace hybridnav::learning
