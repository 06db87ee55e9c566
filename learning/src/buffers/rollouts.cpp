// Lock-step environment slots: starting, stepping and resetting, in this process.
#include "hybridnav/learning/buffers/rollouts.hpp"

#include <string>

#include "hybridnav/core/error.hpp"

namespace hybridnav::learning {

SlotStarted startSlot(Environment& env, const SlotStart& start) {
  if (start.restore) env.restorePersistentState(start.state);
  SlotStarted out;
  out.state = env.persistentState();
  out.obs = env.reset(start.seed);
  const auto act = static_cast<std::size_t>(env.actionDim());
  if (start.replay.size() % act != 0)
    throw core::InputError("rollout slot: " + std::to_string(start.replay.size()) +
                           " replayed action values are not a multiple of the action size " +
                           std::to_string(act));
  for (std::size_t i = 0; i < start.replay.size(); i += act) {
    StepResult s = env.step(
        Eigen::Map<const Eigen::VectorXf>(&start.replay[i], static_cast<Eigen::Index>(act)));
    if (s.terminated || s.truncated)
      throw core::InputError(
          "replaying the current episode ended it early; the environment does not repeat "
          "under reset(seed) and the same actions");
    out.obs = std::move(s.obs);
  }
  return out;
}

void stepSlot(Environment& env, const SlotRequest& request, SlotReply& reply) {
  reply.step = env.step(request.action);
  if (reply.step.terminated || reply.step.truncated) {
    reply.state = env.persistentState();
    reply.reset_obs = env.reset(request.next_seed);
  }
}

LocalRollouts::LocalRollouts(std::vector<std::unique_ptr<Environment>> envs, nn::WorkerPool* pool)
    : envs_(std::move(envs)), pool_(pool) {
  if (envs_.empty()) throw core::InputError("rollouts need at least one environment");
  for (const auto& e : envs_)
    if (!e || e->observationDim() != envs_.front()->observationDim() ||
        e->actionDim() != envs_.front()->actionDim())
      throw core::InputError("rollout environments must all have the same dimensions");
}

std::vector<SlotStarted> LocalRollouts::start(const std::vector<SlotStart>& starts) {
  if (starts.size() != envs_.size())
    throw core::InputError("rollouts: " + std::to_string(starts.size()) + " starts for " +
                           std::to_string(envs_.size()) + " slots");
  std::vector<SlotStarted> out(starts.size());
  nn::parallelFor(pool_, slots(), [&](int e) { out[e] = startSlot(*envs_[e], starts[e]); });
  return out;
}

void LocalRollouts::step(const std::vector<SlotRequest>& requests,
                         std::vector<SlotReply>& replies) {
  if (requests.size() > envs_.size())
    throw core::InputError("rollouts: " + std::to_string(requests.size()) + " requests for " +
                           std::to_string(envs_.size()) + " slots");
  replies.resize(requests.size());
  nn::parallelFor(pool_, static_cast<int>(requests.size()),
                  [&](int e) { stepSlot(*envs_[e], requests[e], replies[e]); });
}

}  // namespace hybridnav::learning
