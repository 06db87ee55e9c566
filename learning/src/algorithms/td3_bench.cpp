// Update throughput measurement behind `hybridnav td3-bench`.
#include "hybridnav/learning/algorithms/td3_bench.hpp"

#include <chrono>

#include "hybridnav/core/random.hpp"
#include "hybridnav/learning/algorithms/budget.hpp"
#include "hybridnav/learning/algorithms/td3.hpp"
#include "hybridnav/learning/buffers/replay_buffer.hpp"
#include "hybridnav/learning/limits.hpp"
#include "hybridnav/nn/blas.hpp"

namespace hybridnav::learning {
namespace {

/// Multiply-adds per sample of one pass through the Linear layers in -> hidden... -> out.
double macs(int in, const std::vector<int>& hidden, int out) {
  double total = 0.0;
  int prev = in;
  for (int h : hidden) {
    total += double(prev) * h;
    prev = h;
  }
  return total + double(prev) * out;
}

/// Matrix-product FLOPs of one update per sample, counting what update() computes: target
/// actor and target critics forward; critics forward and backward (parameter gradients, input
/// gradients below the first layer); every `delay` updates actor and critic 1 forward, the
/// critic's input gradient and the actor's parameter gradients.
double flopsPerSample(int obs, int act, const std::vector<int>& hidden, int critics, int delay) {
  const double a = macs(obs, hidden, act);
  const double c = macs(obs + act, hidden, 1);
  const double a_first = double(obs) * (hidden.empty() ? act : hidden.front());
  const double c_first = double(obs + act) * (hidden.empty() ? 1 : hidden.front());
  const double every = a + critics * (c + c + (2.0 * c - c_first));
  const double delayed = a + c + c + (2.0 * a - a_first);
  return 2.0 * (every + delayed / delay);
}

}  // namespace

Td3BenchResult td3Bench(int observation_dim, const std::vector<int>& hidden, int batch,
                        double min_seconds, int action_dim, std::uint64_t seed) {
  Td3Config config;
  config.actor_hidden = hidden;
  config.critic_hidden = hidden;
  config.batch_size = batch;
  constexpr int kTransitions = 10'000;
  config.buffer_size = kTransitions;
  requireNetworkBudget(config, observation_dim, action_dim);
  core::Rng rng(seed);
  Td3Agent agent(observation_dim, action_dim, config, rng.fork());

  ReplayBuffer buffer(observation_dim, action_dim, kTransitions);
  Eigen::VectorXf obs(observation_dim), next(observation_dim), action(action_dim);
  for (int i = 0; i < kTransitions; ++i) {
    for (auto& v : obs) v = static_cast<float>(rng.normal());
    for (auto& v : next) v = static_cast<float>(rng.normal());
    for (auto& v : action) v = static_cast<float>(rng.uniform(-1.0, 1.0));
    buffer.add(obs, action, static_cast<float>(rng.normal()), next, rng.bernoulli(0.01), false);
  }
  Batch b;
  for (int i = 0; i < 4; ++i) {
    buffer.sample(batch, rng, b);
    agent.update(b);
  }

  Td3BenchResult result;
  const auto start = std::chrono::steady_clock::now();
  do {
    for (int i = 0; i < 4; ++i) {
      buffer.sample(batch, rng, b);
      agent.update(b);
    }
    result.updates += 4;
    result.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  } while (result.seconds < min_seconds);
  result.updates_per_second = static_cast<double>(result.updates) / result.seconds;
  result.gflops =
      result.updates_per_second * batch *
      flopsPerSample(observation_dim, action_dim, hidden, config.num_critics, config.policy_delay) *
      1e-9;
  result.blas_core = nn::blasCoreName();
  result.gemm_kernel = nn::gemmKernelDescription();
  result.blas_threads = nn::blasThreads();
  return result;
}

double td3UpdatesPerSecond(int observation_dim, const std::vector<int>& hidden, int batch) {
  return td3Bench(observation_dim, hidden, batch).updates_per_second;
}

}  // namespace hybridnav::learning
