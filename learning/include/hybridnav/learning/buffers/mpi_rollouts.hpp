#pragma once

#include <functional>
#include <memory>

#include "hybridnav/learning/buffers/rollouts.hpp"
#include "hybridnav/learning/envs/environment.hpp"

namespace hybridnav::learning {

/// \brief Rollout slots on the ranks of an MPI job (OpenMPI): slot e lives on rank
/// 1 + e % (size - 1); rank 0 runs the learner and these Rollouts.
///
/// Every rank builds the same environments from the same config; rank 0 sends each rank the
/// requests of its slots and gathers the replies in slot order, so a training run gives the
/// same result as LocalRollouts on threads. The slots' ranks run serveMpiRollouts(). Nothing
/// here is a transport of its own: messages are MPI_Send / MPI_Recv of packed bytes.
/// Destroying this object (or a call that throws) tells every worker rank to stop.
class MpiRollouts final : public Rollouts {
 public:
  /// \brief `slots` slots of environments with these dimensions; needs MPI initialised with
  /// at least two ranks and this process being rank 0 (InputError otherwise).
  MpiRollouts(int slots, int observation_dim, int action_dim);
  ~MpiRollouts() override;

  int slots() const override { return slots_; }
  int observationDim() const override { return observation_dim_; }
  int actionDim() const override { return action_dim_; }
  std::vector<SlotStarted> start(const std::vector<SlotStart>& starts) override;
  void step(const std::vector<SlotRequest>& requests, std::vector<SlotReply>& replies) override;

 private:
  int rankOf(int slot) const;
  void stopWorkers();

  int slots_, observation_dim_, action_dim_, ranks_;
  bool stopped_ = false;
};

/// \brief The loop of a worker rank (rank >= 1): builds the environments of its slots with
/// `make_env` (one call per slot, in slot order) and serves rank 0's requests until told to
/// stop. An error while serving goes back to rank 0 as a message, which rank 0 rethrows.
void serveMpiRollouts(int slots, const std::function<std::unique_ptr<Environment>()>& make_env);

/// \brief Whether this build has MPI (OpenMPI found when it was configured).
bool mpiBuilt();

/// \brief MPI_Init on construction, MPI_Finalize on destruction (InputError when not built).
class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  int rank_ = 0, size_ = 1;
};

}  // namespace hybridnav::learning
