#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "hybridnav/learning/training/evaluation.hpp"
#include "hybridnav/nn/network.hpp"

namespace hybridnav::learning {

/// \brief One task's evaluation.
struct TaskEvaluation {
  std::string task;  ///< its name
  Evaluation evaluation;
};

/// \brief Evaluates a policy task by task: `episodes` deterministic episodes of every task of
/// the evaluation environment that `env_yaml` describes (held-out seeds from first_seed, task
/// k from first_seed + k * episodes). `overrides` (YAML, may be empty) is merged into the env
/// block first, e.g. "goals: {hard_starts: true}" or "unseen_obstacles: {count: 3}". InputError
/// when the environment has no tasks or the policy does not fit it.
std::vector<TaskEvaluation> evaluateTasks(nn::Mlp& actor, const std::string& env_yaml,
                                          const std::filesystem::path& base_dir, int episodes,
                                          std::uint64_t first_seed = kFirstHeldOutSeed,
                                          const std::string& overrides = "");

}  // namespace hybridnav::learning
