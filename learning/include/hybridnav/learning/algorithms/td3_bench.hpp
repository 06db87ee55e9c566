#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hybridnav::learning {

/// \brief Throughput of Td3Agent::update on this machine (the `hybridnav td3-bench` figure).
struct Td3BenchResult {
  double updates_per_second = 0.0;
  std::int64_t updates = 0;  ///< timed updates
  double seconds = 0.0;      ///< timed wall-clock time, s
  double gflops = 0.0;       ///< matrix-product work of the timed updates per second, GFLOP/s
  std::string blas_core;     ///< OpenBLAS kernel in use (OPENBLAS_CORETYPE changes it)
  std::string gemm_kernel;   ///< gemmKernelDescription(): the float products' kernel
  int blas_threads = 1;
};

/// \brief Times TD3 gradient updates (sampling a batch from a replay buffer of random
/// transitions, then update()) for actor obs-hidden-action and critics (obs+action)-hidden-1,
/// default TD3 settings (two critics, policy delay 2), for at least `min_seconds` after a short
/// warm-up. Single-threaded unless OPENBLAS_NUM_THREADS says otherwise. Throws InputError when
/// the networks exceed requireNetworkBudget's limits (training/budget.hpp).
Td3BenchResult td3Bench(int observation_dim, const std::vector<int>& hidden, int batch,
                        double min_seconds = 2.0, int action_dim = 2, std::uint64_t seed = 0);

/// \brief td3Bench(...).updates_per_second with the defaults.
double td3UpdatesPerSecond(int observation_dim, const std::vector<int>& hidden, int batch);

}  // namespace hybridnav::learning
