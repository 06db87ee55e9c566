#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "hybridnav/learning/envs/environment.hpp"
#include "hybridnav/nn/network.hpp"

namespace hybridnav::learning {

/// \brief How an episode ended, from its last step.
enum class EpisodeOutcome : std::uint8_t {
  Success,    ///< the goal was reached
  Collision,  ///< it ended in a collision
  Timeout,    ///< truncated by the time limit (neither of the above)
  Other,      ///< terminated for another reason
};

/// \brief Success if the step reports it, else collision, else timeout when truncated.
EpisodeOutcome outcomeOf(const StepResult& last_step);

/// \brief Mean and population standard deviation of episode returns (0, 0 when empty).
struct ReturnStats {
  double mean = 0.0;
  double std = 0.0;
};
ReturnStats returnStats(const std::vector<double>& returns);

/// \brief Statistics of deterministic evaluation episodes.
struct Evaluation {
  int episodes = 0;
  double mean_return = 0.0;
  double std_return = 0.0;  ///< population standard deviation over the episodes
  double success_rate = 0.0;
  double collision_rate = 0.0;
  double timeout_rate = 0.0;
  double mean_length = 0.0;  ///< environment steps per episode
  std::vector<double> returns;
};

/// \brief Runs `episodes` episodes with the deterministic action actor(obs); episode e starts
/// from env.reset(first_seed + e). Throws InputError when episodes < 1 or the actor does not
/// fit the environment's dimensions. `on_episode(done, episodes)`, when given, is called after
/// each episode (progress reports); it does not change what is computed.
Evaluation evaluate(nn::Mlp& actor, Environment& env, int episodes, std::uint64_t first_seed,
                    const std::function<void(int done, int episodes)>& on_episode = {});

}  // namespace hybridnav::learning
