#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "hybridnav/learning/algorithms/td3.hpp"
#include "hybridnav/learning/envs/environment.hpp"

namespace hybridnav::learning {

/// \brief Returns of deterministic evaluation episodes.
struct EvalResult {
  double mean_return = 0.0;
  double std_return = 0.0;  ///< population standard deviation over the episodes
  std::vector<double> returns;
};

/// \brief Runs `episodes` episodes with the deterministic policy pi(obs); episode e starts from
/// reset(seed of draw e of Rng(seed)). An episode ends when terminated or truncated.
EvalResult evaluatePolicy(Td3Agent& agent, Environment& env, int episodes, std::uint64_t seed);

/// \brief The returns of `episodes` episodes on seeds drawn from `seed`: each starts with
/// `begin_episode()` (e.g. a recurrent policy's fresh state) and acts with `act(obs)` until it
/// ends. evaluatePolicy and evaluateRecurrentPolicy are this with their agent's actor.
EvalResult evaluateEpisodes(Environment& env, int episodes, std::uint64_t seed,
                            const std::function<void()>& begin_episode,
                            const std::function<Eigen::VectorXf(const Eigen::VectorXf&)>& act);

/// \brief Outcome of trainTd3.
struct TrainResult {
  EvalResult final_eval;                ///< deterministic evaluation after the last step
  std::vector<double> episode_returns;  ///< returns of the finished training episodes
  std::int64_t steps = 0;               ///< environment steps taken
  std::int64_t updates = 0;             ///< gradient updates taken
  double seconds = 0.0;                 ///< wall-clock time of the loop, s
};

/// \brief Called after each finished training episode with (step, episode return).
using EpisodeCallback = std::function<void(std::int64_t, double)>;

/// \brief The minimal off-policy loop: config.warmup_steps uniform random actions, then
/// Gaussian exploration; every train_freq steps (once more than warmup_steps steps were taken,
/// as SB3 does) gradient_steps updates
/// on batches drawn uniformly from a replay buffer of config.buffer_size transitions; finally
/// `eval_episodes` deterministic episodes on eval_env from held-out seeds. All randomness
/// derives from `seed`.
TrainResult trainTd3(Environment& env, Environment& eval_env, const Td3Config& config,
                     std::int64_t steps, std::uint64_t seed, int eval_episodes = 10,
                     const EpisodeCallback& on_episode = {});

}  // namespace hybridnav::learning
