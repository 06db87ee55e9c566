#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "hybridnav/learning/algorithms/recurrent_td3.hpp"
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

/// \brief RL Zoo's TD3 hyperparameters for Pendulum-v1 (rl-baselines3-zoo hyperparams/td3.yml:
/// gamma 0.98, buffer 200000, learning_starts 10000, normal noise 0.1, lr 1e-3, net_arch
/// [400, 300], train_freq one episode with as many gradient steps as it had steps, which for
/// 200-step episodes is train_freq = gradient_steps = 200); SB3 defaults otherwise
/// (batch 256, tau 0.005, policy delay 2, smoothing 0.2 clipped at 0.5).
Td3Config pendulumZooConfig();

/// \brief Trains TD3 on Pendulum-v1 for `steps` environment steps and returns the mean return
/// of 10 deterministic evaluation episodes on held-out seeds. Same seed, same result.
double trainPendulum(const Td3Config& config, std::int64_t steps, std::uint64_t seed);

/// \brief Runs `episodes` episodes with the deterministic recurrent policy, its state reset to
/// zero at every episode start; episode e starts from reset(seed of draw e of Rng(seed)).
EvalResult evaluateRecurrentPolicy(RecurrentTd3Agent& agent, Environment& env, int episodes,
                                   std::uint64_t seed);

/// \brief trainTd3's loop for the recurrent agent: config.warmup_steps uniform random actions,
/// then Gaussian exploration, the actor's state carried along each episode and reset at its
/// start; every train_freq steps past the warm-up gradient_steps updates on sequences from a
/// SequenceReplay of config.buffer_size transitions; finally `eval_episodes` deterministic
/// episodes on eval_env from held-out seeds. All randomness derives from `seed`.
TrainResult trainRecurrentTd3(Environment& env, Environment& eval_env,
                              const RecurrentTd3Config& config, std::int64_t steps,
                              std::uint64_t seed, int eval_episodes = 10);

}  // namespace hybridnav::learning
