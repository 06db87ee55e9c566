// EpisodeSlots: per-slot episode bookkeeping of the learner, and its checkpoint form.
#include "hybridnav/learning/training/episode_slots.hpp"

#include <bit>
#include <cstring>

#include "hybridnav/core/error.hpp"
#include "hybridnav/nn/safetensors.hpp"
#include "training/checkpoint_io.hpp"

namespace hybridnav::learning {

using core::InputError;

namespace {

/// Tensor names of slot e: slot 0 keeps the names of one-environment checkpoints.
std::string slotName(std::size_t e, const std::string& field) {
  return e == 0 ? "trainer." + field : "slot" + std::to_string(e) + "." + field;
}

std::string slotRngName(std::size_t e) {
  return e == 0 ? "rng.episodes" : "rng.episodes" + std::to_string(e);
}

}  // namespace

void EpisodeWindow::push(const FinishedEpisode& e) {
  window_.push_back(e);
  while (window_.size() > static_cast<std::size_t>(capacity_)) window_.pop_front();
}

void EpisodeWindow::assign(std::deque<FinishedEpisode> episodes) {
  window_ = std::move(episodes);
  while (window_.size() > static_cast<std::size_t>(capacity_)) window_.pop_front();
}

EpisodeWindow::Stats EpisodeWindow::stats() const {
  Stats s;
  if (window_.empty()) return s;
  int success = 0, collision = 0, timeout = 0;
  for (const FinishedEpisode& f : window_) {
    s.mean_return += f.episode_return;
    success += f.outcome == EpisodeOutcome::Success;
    collision += f.outcome == EpisodeOutcome::Collision;
    timeout += f.outcome == EpisodeOutcome::Timeout;
  }
  const double n = double(window_.size());
  s.mean_return /= n;
  s.success_rate = success / n;
  s.collision_rate = collision / n;
  s.timeout_rate = timeout / n;
  return s;
}

EpisodeSlots::EpisodeSlots(Rollouts& rollouts, std::vector<core::Rng> streams)
    : rollouts_(&rollouts) {
  if (static_cast<int>(streams.size()) != rollouts.slots())
    throw InputError("episode slots: " + std::to_string(streams.size()) + " seed streams for " +
                     std::to_string(rollouts.slots()) + " rollout slots");
  slots_.resize(streams.size());
  for (std::size_t e = 0; e < streams.size(); ++e) slots_[e].episode_rng = streams[e];
}

void EpisodeSlots::start(const std::vector<SlotStart>& starts) {
  std::vector<SlotStarted> started = rollouts_->start(starts);
  for (std::size_t e = 0; e < slots_.size(); ++e) {
    Slot& slot = slots_[e];
    slot.seed = starts[e].seed;
    slot.env_state = std::move(started[e].state);
    slot.actions = starts[e].replay;
    slot.obs = std::move(started[e].obs);
  }
}

void EpisodeSlots::startFresh() {
  std::vector<SlotStart> starts(slots_.size());
  for (std::size_t e = 0; e < slots_.size(); ++e) {
    starts[e].seed = slots_[e].episode_rng.uniformIndex(kFirstHeldOutSeed);
    slots_[e].episode_return = 0.0;
  }
  start(starts);
}

SlotRequest EpisodeSlots::request(int e, Eigen::VectorXf action) const {
  core::Rng peek = slots_[static_cast<std::size_t>(e)].episode_rng;
  return {std::move(action), peek.uniformIndex(kFirstHeldOutSeed)};
}

std::optional<FinishedEpisode> EpisodeSlots::book(int e, const SlotRequest& request,
                                                  SlotReply& reply) {
  Slot& slot = slots_[static_cast<std::size_t>(e)];
  StepResult& s = reply.step;
  slot.actions.insert(slot.actions.end(), request.action.data(),
                      request.action.data() + request.action.size());
  slot.episode_return += s.reward;
  if (!s.terminated && !s.truncated) {
    slot.obs = s.obs;
    return std::nullopt;
  }
  const FinishedEpisode done{slot.episode_return, outcomeOf(s)};
  slot.seed = slot.episode_rng.uniformIndex(kFirstHeldOutSeed);
  if (slot.seed != request.next_seed)
    throw InputError("episode slots: slot " + std::to_string(e) +
                     " was asked to reset with another seed than its stream gives");
  slot.env_state = std::move(reply.state);
  slot.actions.clear();
  slot.episode_return = 0.0;
  slot.obs = std::move(reply.reset_obs);
  return done;
}

void EpisodeSlots::save(nn::SafeTensors& st) const {
  detail::addScalar<std::int64_t>(st, "trainer.envs", static_cast<std::int64_t>(slots_.size()));
  for (std::size_t e = 0; e < slots_.size(); ++e) {
    const Slot& slot = slots_[e];
    detail::addRng(st, slotRngName(e), slot.episode_rng);
    detail::addScalar<std::uint64_t>(st, slotName(e, "episode_seed"), slot.seed);
    detail::addScalar<double>(st, slotName(e, "episode_return"), slot.episode_return);
    const auto act = static_cast<std::int64_t>(rollouts_->actionDim());
    st.add<float>(slotName(e, "episode_actions"),
                  {static_cast<std::int64_t>(slot.actions.size()) / act, act}, slot.actions);
    st.add<float>(
        slotName(e, "obs"), {slot.obs.size()},
        std::span<const float>(slot.obs.data(), static_cast<std::size_t>(slot.obs.size())));
    st.add<std::uint8_t>(slotName(e, "env_state"),
                         {static_cast<std::int64_t>(slot.env_state.size())},
                         detail::bytesOf(slot.env_state));
  }
}

void EpisodeSlots::restore(const nn::SafeTensors& st, int observation_dim, int action_dim) {
  const std::string& where = st.source();
  const std::int64_t envs =
      st.find("trainer.envs") ? detail::readScalar<std::int64_t>(st, "trainer.envs") : 1;
  if (envs != static_cast<std::int64_t>(slots_.size()))
    throw InputError(where + ": written for trainer.envs = " + std::to_string(envs) +
                     ", the config has " + std::to_string(slots_.size()));
  std::vector<SlotStart> starts(slots_.size());
  std::vector<std::vector<float>> saved_obs(slots_.size());
  for (std::size_t e = 0; e < slots_.size(); ++e) {
    Slot& slot = slots_[e];
    detail::readRng(st, slotRngName(e), slot.episode_rng);
    slot.seed = detail::readScalar<std::uint64_t>(st, slotName(e, "episode_seed"));
    slot.episode_return = detail::readScalar<double>(st, slotName(e, "episode_return"));
    const std::string actions_name = slotName(e, "episode_actions");
    const nn::TensorData& actions = st.require(actions_name);
    if (actions.shape.size() != 2 || actions.shape[1] != action_dim)
      throw InputError(where + ": tensor '" + actions_name + "' has shape " +
                       nn::shapeText(actions.shape));
    starts[e] = {true, detail::stringOf(st.readAny<std::uint8_t>(slotName(e, "env_state"))),
                 slot.seed, st.read<float>(actions_name, actions.shape)};
    saved_obs[e] = st.read<float>(slotName(e, "obs"), {observation_dim});
  }
  try {
    start(starts);
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
  for (std::size_t e = 0; e < slots_.size(); ++e) {
    const Eigen::VectorXf& obs = slots_[e].obs;
    if (obs.size() != observation_dim ||
        std::memcmp(obs.data(), saved_obs[e].data(), saved_obs[e].size() * sizeof(float)))
      throw InputError(where +
                       ": replaying the current episode gives a different observation; the "
                       "environment does not repeat under reset(seed) and the same actions");
  }
}

}  // namespace hybridnav::learning
