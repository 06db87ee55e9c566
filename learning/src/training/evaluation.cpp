// Deterministic evaluation episodes and their outcome statistics.
#include "hybridnav/learning/training/evaluation.hpp"

#include <cmath>
#include <string>

#include "hybridnav/core/error.hpp"

namespace hybridnav::learning {

EpisodeOutcome outcomeOf(const StepResult& last_step) {
  if (last_step.success) return EpisodeOutcome::Success;
  if (last_step.collision) return EpisodeOutcome::Collision;
  if (last_step.truncated) return EpisodeOutcome::Timeout;
  return EpisodeOutcome::Other;
}

ReturnStats returnStats(const std::vector<double>& returns) {
  if (returns.empty()) return {};
  const double n = static_cast<double>(returns.size());
  double sum = 0.0;
  for (double r : returns) sum += r;
  const double mean = sum / n;
  double sq = 0.0;
  for (double r : returns) sq += (r - mean) * (r - mean);
  return {mean, std::sqrt(sq / n)};
}

Evaluation evaluate(nn::Mlp& actor, Environment& env, int episodes, std::uint64_t first_seed,
                    const std::function<void(int done, int episodes)>& on_episode) {
  if (episodes < 1)
    throw core::InputError("evaluation episodes must be >= 1, got " + std::to_string(episodes));
  if (actor.inputDim() != env.observationDim() || actor.outputDim() != env.actionDim())
    throw core::InputError("policy maps " + std::to_string(actor.inputDim()) + " -> " +
                           std::to_string(actor.outputDim()) +
                           " values, the environment has observations of " +
                           std::to_string(env.observationDim()) + " and actions of " +
                           std::to_string(env.actionDim()));
  Evaluation ev;
  ev.episodes = episodes;
  std::int64_t steps = 0;
  int success = 0, collision = 0, timeout = 0;
  for (int e = 0; e < episodes; ++e) {
    Eigen::VectorXf obs = env.reset(first_seed + static_cast<std::uint64_t>(e));
    double total = 0.0;
    for (;;) {
      StepResult s = env.step(actor.forward(obs).col(0));
      total += s.reward;
      ++steps;
      if (s.terminated || s.truncated) {
        const EpisodeOutcome o = outcomeOf(s);
        success += o == EpisodeOutcome::Success;
        collision += o == EpisodeOutcome::Collision;
        timeout += o == EpisodeOutcome::Timeout;
        break;
      }
      obs = std::move(s.obs);
    }
    ev.returns.push_back(total);
    if (on_episode) on_episode(e + 1, episodes);
  }
  const ReturnStats stats = returnStats(ev.returns);
  ev.mean_return = stats.mean;
  ev.std_return = stats.std;
  ev.success_rate = double(success) / episodes;
  ev.collision_rate = double(collision) / episodes;
  ev.timeout_rate = double(timeout) / episodes;
  ev.mean_length = double(steps) / episodes;
  return ev;
}

}  // namespace hybridnav::learning
