// Minimal TD3 training loop and deterministic evaluation.
#include "hybridnav/learning/training/train_loop.hpp"

#include <chrono>
#include <string>

#include "hybridnav/core/error.hpp"
#include "hybridnav/core/random.hpp"
#include "hybridnav/learning/buffers/replay_buffer.hpp"
#include "hybridnav/learning/envs/pendulum.hpp"
#include "hybridnav/learning/training/evaluation.hpp"

namespace hybridnav::learning {

EvalResult evaluateEpisodes(Environment& env, int episodes, std::uint64_t seed,
                            const std::function<void()>& begin_episode,
                            const std::function<Eigen::VectorXf(const Eigen::VectorXf&)>& act) {
  if (episodes < 1)
    throw core::InputError("evaluation episodes must be >= 1, got " + std::to_string(episodes));
  core::Rng seeds(seed);
  EvalResult result;
  for (int e = 0; e < episodes; ++e) {
    Eigen::VectorXf obs = env.reset(seeds.next());
    begin_episode();
    double total = 0.0;
    for (;;) {
      StepResult s = env.step(act(obs));
      total += s.reward;
      if (s.terminated || s.truncated) break;
      obs = std::move(s.obs);
    }
    result.returns.push_back(total);
  }
  const ReturnStats stats = returnStats(result.returns);
  result.mean_return = stats.mean;
  result.std_return = stats.std;
  return result;
}

EvalResult evaluatePolicy(Td3Agent& agent, Environment& env, int episodes, std::uint64_t seed) {
  return evaluateEpisodes(
      env, episodes, seed, [] {}, [&](const Eigen::VectorXf& obs) { return agent.act(obs); });
}

TrainResult trainTd3(Environment& env, Environment& eval_env, const Td3Config& config,
                     std::int64_t steps, std::uint64_t seed, int eval_episodes,
                     const EpisodeCallback& on_episode) {
  config.validate();
  const auto start = std::chrono::steady_clock::now();
  core::Rng master(seed);
  Td3Agent agent(env.observationDim(), env.actionDim(), config, master.fork());
  core::Rng sample_rng(master.fork());
  core::Rng episode_seeds(master.fork());
  const std::uint64_t eval_seed = master.fork();
  ReplayBuffer buffer(env.observationDim(), env.actionDim(), config.buffer_size);
  Batch batch;

  TrainResult result;
  Eigen::VectorXf obs = env.reset(episode_seeds.next());
  double episode_return = 0.0;
  for (std::int64_t t = 0; t < steps; ++t) {
    const Eigen::VectorXf action =
        t < config.warmup_steps ? agent.randomAction() : agent.explore(obs, t);
    StepResult s = env.step(action);
    buffer.add(obs, action, static_cast<float>(s.reward), s.obs, s.terminated, s.truncated);
    episode_return += s.reward;
    if (s.terminated || s.truncated) {
      result.episode_returns.push_back(episode_return);
      if (on_episode) on_episode(t + 1, episode_return);
      episode_return = 0.0;
      obs = env.reset(episode_seeds.next());
    } else {
      obs = std::move(s.obs);
    }
    if (t + 1 > config.warmup_steps && (t + 1) % config.train_freq == 0) {
      for (int g = 0; g < config.gradient_steps; ++g) {
        buffer.sample(config.batch_size, sample_rng, batch);
        agent.update(batch);
      }
    }
  }
  result.steps = steps;
  result.updates = agent.updates();
  result.final_eval = evaluatePolicy(agent, eval_env, eval_episodes, eval_seed);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

Td3Config pendulumZooConfig() {
  Td3Config c;
  c.actor_hidden = {400, 300};
  c.critic_hidden = {400, 300};
  c.gamma = 0.98f;
  c.actor_lr = 1e-3;
  c.critic_lr = 1e-3;
  c.buffer_size = 200'000;
  c.warmup_steps = 10'000;
  c.exploration_noise = 0.1f;
  c.exploration_noise_final = 0.1f;
  c.train_freq = PendulumEnv::kMaxSteps;
  c.gradient_steps = PendulumEnv::kMaxSteps;
  return c;
}

double trainPendulum(const Td3Config& config, std::int64_t steps, std::uint64_t seed) {
  PendulumEnv env;
  PendulumEnv eval_env;
  return trainTd3(env, eval_env, config, steps, seed).final_eval.mean_return;
}

}  // namespace hybridnav::learning
