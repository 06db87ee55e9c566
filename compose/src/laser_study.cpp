// The laser-navigation study: per-task training of end-to-end DDPG, ADDPG and APPO, task by
// task evaluation (plain, hard starts, unseen obstacles) and the office -> warehouse transfer.
#include "hybridnav/compose/laser_study.hpp"

#include <chrono>
#include <fstream>
#include <sstream>

#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/policy.hpp"
#include "hybridnav/learning/training/train_config.hpp"
#include "hybridnav/learning/training/training_run.hpp"

namespace hybridnav::compose {
namespace {

using core::InputError;

}  // namespace

void LaserStudyConfig::validate() const {
  if (episodes < 1 || episodes > 10'000)
    throw InputError("laser study: episodes must be in [1, 10000], got " +
                     std::to_string(episodes));
  if (steps < 0 || steps > 1'000'000'000)
    throw InputError("laser study: steps must be in [0, 1e9]");
}

MethodTasks trainedMethod(const LaserStudyConfig& config, const std::string& method,
                          const std::string& scene, const std::filesystem::path& init,
                          const std::string& name) {
  MethodTasks out;
  out.method = name.empty() ? method : name;
  out.policy = config.out_dir / (out.method + "_" + scene + ".safetensors");
  const std::filesystem::path source =
      config.config_dir / ("laser_" + method + "_" + scene + ".yaml");
  learning::TrainingConfig tc = learning::loadTrainingConfig(source);
  if (config.steps > 0) tc.trainer.steps = config.steps;
  tc.trainer.log = config.out_dir / (out.method + "_" + scene + ".csv");
  if (config.retrain || !std::filesystem::exists(out.policy)) {
    std::filesystem::create_directories(config.out_dir);
    const auto start = std::chrono::steady_clock::now();
    const auto run = learning::makeTrainingRun(tc);
    if (!init.empty()) run->init(init);
    run->run({});
    run->savePolicy(out.policy);
    out.train_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return out;
}

std::vector<MethodTasks> laserTasksStudy(const LaserStudyConfig& config,
                                         const std::string& overrides,
                                         const StudyProgress& progress) {
  config.validate();
  std::vector<MethodTasks> results;
  const std::vector<std::string> methods{"e2e", "addpg", "appo"};
  long done = 0;
  for (const std::string& method : methods) {
    MethodTasks m = trainedMethod(config, method, "office");
    const learning::TrainingConfig tc =
        learning::loadTrainingConfig(config.config_dir / ("laser_" + method + "_office.yaml"));
    learning::LoadedPolicy policy = learning::loadPolicy(m.policy);
    m.tasks = learning::evaluateTasks(policy.actor, tc.env_yaml, tc.base_dir, config.episodes,
                                      learning::kFirstHeldOutSeed, overrides);
    results.push_back(std::move(m));
    if (progress) progress(++done, static_cast<long>(methods.size()));
  }
  return results;
}

std::vector<MethodTasks> laserTransferStudy(const LaserStudyConfig& config,
                                            const StudyProgress& progress) {
  config.validate();
  const MethodTasks office = trainedMethod(config, "appo", "office");
  if (progress) progress(1, 3);
  std::vector<MethodTasks> results{
      trainedMethod(config, "appo", "warehouse", office.policy, "appo-init"),
      trainedMethod(config, "appo", "warehouse", {}, "appo-scratch")};
  if (progress) progress(2, 3);
  const learning::TrainingConfig tc =
      learning::loadTrainingConfig(config.config_dir / "laser_appo_warehouse.yaml");
  for (MethodTasks& m : results) {
    learning::LoadedPolicy policy = learning::loadPolicy(m.policy);
    m.tasks = learning::evaluateTasks(policy.actor, tc.env_yaml, tc.base_dir, config.episodes);
  }
  if (progress) progress(3, 3);
  return results;
}

}  // namespace hybridnav::compose
