// The C++ side of the Python module's tests, on the library's own path (the training config
// loader and makeEnvironment, as `hybridnav train` and `hybridnav eval` build environments):
//   nav_env_reference trace CONFIG SEED STEPS train|eval
//     resets the environment with SEED and steps it with the actions
//     a_t = (sin(0.37 t + 0.1), 0.8 cos(0.23 t)) until the episode ends or STEPS steps; prints
//     one line per observation: reward terminated truncated obs...
//   nav_env_reference actions POLICY single|batch
//     reads one observation per line from stdin, prints the policy's action per line: one
//     forward pass per observation (single), or one pass over all of them (batch).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/envs/env_registry.hpp"
#include "hybridnav/learning/policy.hpp"
#include "hybridnav/learning/training/train_config.hpp"

namespace {

void printRow(double reward, bool terminated, bool truncated, const Eigen::VectorXf& obs) {
  std::printf("%.17g %d %d", reward, terminated ? 1 : 0, truncated ? 1 : 0);
  for (Eigen::Index k = 0; k < obs.size(); ++k) std::printf(" %.9g", obs[k]);
  std::printf("\n");
}

int trace(const std::string& config_path, std::uint64_t seed, int steps, bool eval) {
  using namespace hybridnav::learning;
  const TrainingConfig config = loadTrainingConfig(config_path);
  EnvironmentHandle env = makeEnvironment(config.env_yaml, config.base_dir);
  Environment& e = eval ? *env.eval : *env.train;
  printRow(0.0, false, false, e.reset(seed));
  for (int t = 0; t < steps; ++t) {
    Eigen::VectorXf a(2);
    a << static_cast<float>(std::sin(0.37 * t + 0.1)), static_cast<float>(0.8 * std::cos(0.23 * t));
    const StepResult r = e.step(a);
    printRow(r.reward, r.terminated, r.truncated, r.obs);
    if (r.terminated || r.truncated) break;
  }
  return 0;
}

int actions(const std::string& policy_path, bool batch) {
  hybridnav::learning::LoadedPolicy policy = hybridnav::learning::loadPolicy(policy_path);
  const int dim = policy.actor.inputDim();
  std::vector<float> v;
  std::string line;
  while (std::getline(std::cin, line)) {
    std::istringstream in(line);
    float x = 0.0f;
    while (in >> x) v.push_back(x);
  }
  const auto rows = static_cast<Eigen::Index>(v.size()) / dim;
  const Eigen::Map<const hybridnav::nn::Mlp::Matrix> obs(v.data(), dim, rows);
  auto print = [](const hybridnav::nn::Mlp::Matrix& y, Eigen::Index col) {
    for (Eigen::Index k = 0; k < y.rows(); ++k) std::printf(k ? " %.9g" : "%.9g", y(k, col));
    std::printf("\n");
  };
  if (batch) {
    const auto& y = policy.actor.forward(obs);
    for (Eigen::Index c = 0; c < rows; ++c) print(y, c);
  } else {
    for (Eigen::Index c = 0; c < rows; ++c) print(policy.actor.forward(obs.col(c)), 0);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string mode = argc > 1 ? argv[1] : "";
    if (mode == "trace" && argc == 6)
      return trace(argv[2], std::stoull(argv[3]), std::stoi(argv[4]),
                   std::string(argv[5]) == "eval");
    if (mode == "actions" && argc == 4) return actions(argv[2], std::string(argv[3]) == "batch");
  } catch (const hybridnav::core::InputError& e) {
    std::cerr << "nav_env_reference: " << e.what() << '\n';
    return 2;
  }
  std::cerr << "usage: nav_env_reference trace CONFIG SEED STEPS train|eval | actions POLICY "
               "single|batch\n";
  return 2;
}
