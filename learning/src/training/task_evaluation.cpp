// Task-by-task evaluation of a policy on an environment with fixed tasks.
#include "hybridnav/learning/training/task_evaluation.hpp"

#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/envs/env_registry.hpp"

namespace hybridnav::learning {

std::vector<TaskEvaluation> evaluateTasks(nn::Mlp& actor, const std::string& env_yaml,
                                          const std::filesystem::path& base_dir, int episodes,
                                          std::uint64_t first_seed, const std::string& overrides) {
  const std::string yaml =
      overrides.empty() ? env_yaml : mergeYaml(env_yaml, overrides, "evaluation overrides");
  EnvironmentHandle env = makeEnvironment(yaml, base_dir);
  Environment& eval = *env.eval;
  if (eval.tasks() < 1) throw core::InputError("task evaluation: the environment has no tasks");
  std::vector<TaskEvaluation> out;
  for (int k = 0; k < eval.tasks(); ++k) {
    eval.selectTask(k);
    out.push_back(
        {eval.taskName(k), evaluate(actor, eval, episodes,
                                    first_seed + static_cast<std::uint64_t>(k) *
                                                     static_cast<std::uint64_t>(episodes))});
  }
  return out;
}

}  // namespace hybridnav::learning
