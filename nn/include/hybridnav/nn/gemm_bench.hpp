#pragma once

#include <string>
#include <vector>

namespace hybridnav::nn {

/// \brief One float matrix product of a network pass, column-major as the networks issue it:
/// C (m x n) = op(A) op(B), op(A) m x k.
struct GemmShape {
  std::string role;  ///< e.g. "800->600 forward", "800->600 weight grad"
  bool trans_a = false;
  bool trans_b = false;
  int m = 0, n = 0, k = 0;
  double per_update = 0.0;  ///< how many times one TD3 update issues it (0.5: every 2nd update)

  double flops() const { return 2.0 * m * n * k; }
};

/// \brief The distinct products of one TD3 update (twin critics, policy delay 2) for actor
/// obs-hidden-action and critics (obs+action)-hidden-1 at a minibatch size, with how often
/// each runs: forward W^T x, weight gradient x dy^T and input gradient W dy per Linear layer,
/// counted as td3Bench's FLOP total counts them (no input gradient below a first layer whose
/// input is data).
std::vector<GemmShape> td3UpdateShapes(int observation_dim, const std::vector<int>& hidden,
                                       int action_dim, int batch);

/// \brief GFLOP/s of one kernel on one shape: random operands, a warm-up call, then repeated
/// calls on the same (cache-hot) operands for at least `min_seconds` on the calling thread.
/// Throws InputError for a kernel not built or not loadable here (setGemmKernel's message).
double gemmShapeGflops(const std::string& kernel, const GemmShape& shape, double min_seconds);

/// \brief The rate of a whole mix of shapes on one kernel from per-shape rates: the mix's
/// FLOPs over the time its products take, sum(per_update * flops) / sum(per_update * flops /
/// rate). Rates must be positive and match the shapes one to one.
double mixGflops(const std::vector<GemmShape>& shapes, const std::vector<double>& gflops);

}  // namespace hybridnav::nn
