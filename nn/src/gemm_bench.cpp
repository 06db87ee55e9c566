// Per-shape timing of the float GEMM kernels behind `hybridnav gemm-bench`.
#include "hybridnav/nn/gemm_bench.hpp"

#include <chrono>
#include <stdexcept>

#include "gemm.hpp"
#include "hybridnav/core/random.hpp"
#include "hybridnav/nn/blas.hpp"

namespace hybridnav::nn {
namespace {

/// Appends the three products of a Linear layer in -> out at `batch`, each issued `times`
/// times per update for forward and weight gradient and `input_times` for the input gradient.
void addLayer(std::vector<GemmShape>& shapes, const std::string& net, int in, int out, int batch,
              double forward, double weight_grad, double input_grad) {
  const std::string name = net + " " + std::to_string(in) + "->" + std::to_string(out);
  // network.cpp: y = W^T x with W stored in x out; dW = x dy^T; dx = W dy.
  if (forward > 0) shapes.push_back({name + " forward", true, false, out, batch, in, forward});
  if (weight_grad > 0)
    shapes.push_back({name + " weight grad", false, true, in, out, batch, weight_grad});
  if (input_grad > 0)
    shapes.push_back({name + " input grad", false, false, in, batch, out, input_grad});
}

/// The layers of in -> hidden... -> out, with the first layer's input gradient counted only
/// when `first_input_grad` holds.
void addNetwork(std::vector<GemmShape>& shapes, const std::string& net, int in,
                const std::vector<int>& hidden, int out, int batch, double forward,
                double weight_grad, double input_grad, double first_input_grad) {
  std::vector<int> widths{in};
  widths.insert(widths.end(), hidden.begin(), hidden.end());
  widths.push_back(out);
  for (std::size_t i = 0; i + 1 < widths.size(); ++i)
    addLayer(shapes, net, widths[i], widths[i + 1], batch, forward, weight_grad,
             i == 0 ? first_input_grad : input_grad);
}

}  // namespace

std::vector<GemmShape> td3UpdateShapes(int observation_dim, const std::vector<int>& hidden,
                                       int action_dim, int batch) {
  constexpr double kCritics = 2.0;
  constexpr double kDelay = 2.0;
  std::vector<GemmShape> shapes;
  // Actor: target forward every update; forward, parameter and input gradients (not below
  // the first layer) every kDelay updates.
  addNetwork(shapes, "actor", observation_dim, hidden, action_dim, batch, 1.0 + 1.0 / kDelay,
             1.0 / kDelay, 1.0 / kDelay, 0.0);
  // Critics: per critic a target forward, a forward and a backward every update (input
  // gradients not below the first layer); critic 1 again every kDelay updates, forward and
  // the input gradient down to the action.
  addNetwork(shapes, "critic", observation_dim + action_dim, hidden, 1, batch,
             2.0 * kCritics + 1.0 / kDelay, kCritics, kCritics + 1.0 / kDelay, 1.0 / kDelay);
  return shapes;
}

double gemmShapeGflops(const std::string& kernel, const GemmShape& s, double min_seconds) {
  if (s.m <= 0 || s.n <= 0 || s.k <= 0) throw std::invalid_argument("gemm shape: empty product");
  const std::string previous = gemmKernel();
  setGemmKernel(kernel);
  const int lda = s.trans_a ? s.k : s.m;  // A is stored lda x (trans ? m : k)
  const int ldb = s.trans_b ? s.n : s.k;
  std::vector<float> a(static_cast<std::size_t>(s.m) * s.k), b(static_cast<std::size_t>(s.k) * s.n),
      c(static_cast<std::size_t>(s.m) * s.n, 0.0f);
  core::Rng rng(1);
  for (float& v : a) v = static_cast<float>(rng.uniform(-1.0, 1.0));
  for (float& v : b) v = static_cast<float>(rng.uniform(-1.0, 1.0));
  auto call = [&] {
    detail::gemm(s.trans_a, s.trans_b, s.m, s.n, s.k, 1.0f, a.data(), lda, b.data(), ldb, 0.0f,
                 c.data(), s.m);
  };
  call();
  long calls = 0;
  double seconds = 0.0;
  const auto start = std::chrono::steady_clock::now();
  do {
    for (int i = 0; i < 4; ++i) call();
    calls += 4;
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  } while (seconds < min_seconds);
  setGemmKernel(previous);
  return s.flops() * static_cast<double>(calls) / seconds * 1e-9;
}

double mixGflops(const std::vector<GemmShape>& shapes, const std::vector<double>& gflops) {
  if (shapes.size() != gflops.size() || shapes.empty())
    throw std::invalid_argument("mixGflops: one rate per shape");
  double work = 0.0, time = 0.0;
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    if (!(gflops[i] > 0.0)) throw std::invalid_argument("mixGflops: rates must be positive");
    work += shapes[i].per_update * shapes[i].flops();
    time += shapes[i].per_update * shapes[i].flops() / gflops[i];
  }
  return work / time;
}

}  // namespace hybridnav::nn
