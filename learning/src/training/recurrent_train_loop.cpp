// The off-policy loop and deterministic evaluation for RecurrentTd3Agent.
#include <chrono>
#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/core/random.hpp"
#include "hybridnav/learning/algorithms/recurrent_td3.hpp"
#include "hybridnav/learning/training/evaluation.hpp"
#include "hybridnav/learning/training/train_loop.hpp"

namespace hybridnav::learning {

EvalResult evaluateRecurrentPolicy(RecurrentTd3Agent& agent, Environment& env, int episodes,
                                   std::uint64_t seed) {
  RecurrentTd3Agent::State state;
  return evaluateEpisodes(
      env, episodes, seed, [&] { state = agent.initialState(); },
      [&](const Eigen::VectorXf& obs) { return agent.act(obs, state); });
}

TrainResult trainRecurrentTd3(Environment& env, Environment& eval_env,
                              const RecurrentTd3Config& config, std::int64_t steps,
                              std::uint64_t seed, int eval_episodes) {
  config.validate();
  const auto start = std::chrono::steady_clock::now();
  core::Rng master(seed);
  RecurrentTd3Agent agent(env.observationDim(), env.actionDim(), config, master.fork());
  core::Rng sample_rng(master.fork());
  core::Rng episode_seeds(master.fork());
  const std::uint64_t eval_seed = master.fork();
  SequenceReplay replay(env.observationDim(), env.actionDim(), config.buffer_size);
  SequenceBatch batch;

  TrainResult result;
  Eigen::VectorXf obs = env.reset(episode_seeds.next());
  RecurrentTd3Agent::State state = agent.initialState();
  double episode_return = 0.0;
  for (std::int64_t t = 0; t < steps; ++t) {
    Eigen::VectorXf action = agent.explore(obs, state);  // carries the state during warm-up too
    if (t < config.warmup_steps) action = agent.randomAction();
    StepResult s = env.step(action);
    replay.add(obs, action, static_cast<float>(s.reward), s.obs, s.terminated, s.truncated);
    episode_return += s.reward;
    if (s.terminated || s.truncated) {
      result.episode_returns.push_back(episode_return);
      episode_return = 0.0;
      obs = env.reset(episode_seeds.next());
      state = agent.initialState();
    } else {
      obs = std::move(s.obs);
    }
    if (t + 1 > config.warmup_steps && (t + 1) % config.train_freq == 0) {
      for (int g = 0; g < config.gradient_steps; ++g) {
        replay.sample(config.batch_size, config.burn_in, config.train_length, sample_rng, batch);
        agent.update(batch);
      }
    }
  }
  result.steps = steps;
  result.updates = agent.updates();
  result.final_eval = evaluateRecurrentPolicy(agent, eval_env, eval_episodes, eval_seed);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace hybridnav::learning
