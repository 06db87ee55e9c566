#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hybridnav/learning/envs/environment.hpp"
#include "hybridnav/nn/worker_pool.hpp"

namespace hybridnav::learning {

/// \brief How an environment copy (a slot) starts its current episode: fresh, or rebuilt
/// from a checkpoint by restoring its persistent state, resetting with the episode's seed and
/// replaying the episode's actions.
struct SlotStart {
  bool restore = false;       ///< restore `state` first (resume); false: keep the env's own
  std::string state;          ///< Environment::persistentState() to restore
  std::uint64_t seed = 0;     ///< reset seed of the episode
  std::vector<float> replay;  ///< actions taken so far in the episode, action after action
};

/// \brief What a slot reports after starting: its persistent state before the reset, and the
/// observation after the reset and replay.
struct SlotStarted {
  std::string state;
  Eigen::VectorXf obs;
};

/// \brief One lock-step request to a slot: its action, and the reset seed of its next episode
/// in case this step ends the current one.
struct SlotRequest {
  Eigen::VectorXf action;
  std::uint64_t next_seed = 0;
};

/// \brief The reply: the step; when it ended the episode, also the slot's persistent state
/// after the episode (before the reset) and the first observation of the next episode.
struct SlotReply {
  StepResult step;
  std::string state;
  Eigen::VectorXf reset_obs;
};

/// \brief Starts a slot's environment as `start` says (InputError when the replay ends the
/// episode early).
SlotStarted startSlot(Environment& env, const SlotStart& start);
/// \brief Steps a slot's environment and, when the episode ends, resets it with next_seed.
void stepSlot(Environment& env, const SlotRequest& request, SlotReply& reply);

/// \brief The environment copies of a training run, stepped in lock-step: every call steps
/// the first `requests.size()` slots once, and replies come back in slot order.
///
/// Slot results depend only on the slot's environment and its requests, never on where or
/// when a slot runs; that is what lets threads and MPI ranks give the same training run.
class Rollouts {
 public:
  virtual ~Rollouts() = default;
  virtual int slots() const = 0;
  virtual int observationDim() const = 0;
  virtual int actionDim() const = 0;
  /// \brief Starts every slot (starts.size() == slots()).
  virtual std::vector<SlotStarted> start(const std::vector<SlotStart>& starts) = 0;
  /// \brief Steps slots 0 .. requests.size()-1; `replies` is resized to match.
  virtual void step(const std::vector<SlotRequest>& requests, std::vector<SlotReply>& replies) = 0;
};

/// \brief Slots in this process, stepped in parallel on a worker pool (or in order without).
class LocalRollouts final : public Rollouts {
 public:
  /// \brief Takes the environments (at least one, equal dimensions); `pool` may be null and
  /// must outlive this object.
  LocalRollouts(std::vector<std::unique_ptr<Environment>> envs, nn::WorkerPool* pool);

  int slots() const override { return static_cast<int>(envs_.size()); }
  int observationDim() const override { return envs_.front()->observationDim(); }
  int actionDim() const override { return envs_.front()->actionDim(); }
  std::vector<SlotStarted> start(const std::vector<SlotStart>& starts) override;
  void step(const std::vector<SlotRequest>& requests, std::vector<SlotReply>& replies) override;
  Environment& env(int slot) { return *envs_.at(static_cast<std::size_t>(slot)); }

 private:
  std::vector<std::unique_ptr<Environment>> envs_;
  nn::WorkerPool* pool_;
};

}  // namespace hybridnav::learning
