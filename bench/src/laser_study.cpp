// The laser-navigation study: per-task training of end-to-end DDPG, ADDPG and APPO, task by
// task evaluation (plain, hard starts, unseen obstacles) and the office -> warehouse transfer.
#include "hybridnav/bench/laser_study.hpp"

#include <chrono>
#include <fstream>
#include <sstream>

#include "hybridnav/bench/plot.hpp"
#include "hybridnav/learning/policy.hpp"
#include "hybridnav/learning/ppo_trainer.hpp"
#include "hybridnav/learning/train_config.hpp"
#include "hybridnav/world/atomic_file.hpp"
#include "hybridnav/world/error.hpp"

namespace hybridnav::bench {
namespace {

using world::InputError;

/// (step, eval_success) of the rows of a training log that hold an evaluation.
std::pair<std::vector<double>, std::vector<double>> evalCurve(const std::filesystem::path& csv) {
  std::istringstream in(world::readFile(csv));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) header.push_back(h);
  const auto column = [&](const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    throw InputError(csv.string() + ": no column '" + name + "'");
  };
  const std::size_t step_col = column("step"), success_col = column("eval_success");
  std::vector<double> steps, success;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line + ",");
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    if (cells.size() <= success_col || cells[success_col].empty()) continue;
    steps.push_back(std::stod(cells[step_col]));
    success.push_back(std::stod(cells[success_col]));
  }
  return {steps, success};
}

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
                                            const std::filesystem::path& png,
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
  if (!png.empty()) {
    Panel p;
    p.title = "APPO on the warehouse tasks";
    p.x_label = "environment steps";
    p.y_label = "evaluation success rate";
    p.y_range = {{0.0, 1.02}};
    for (std::size_t k = 0; k < results.size(); ++k) {
      const auto [steps, success] =
          evalCurve(config.out_dir / (results[k].method + "_warehouse.csv"));
      p.series.push_back(
          {results[k].method == "appo-init" ? "from the office policy (--init)" : "from scratch",
           steps, success, paletteColour(k), false, true});
    }
    writeChart(png, {p}, 640, 400);
  }
  return results;
}

}  // namespace hybridnav::bench
