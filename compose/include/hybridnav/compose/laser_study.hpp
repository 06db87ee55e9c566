#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "hybridnav/compose/studies.hpp"
#include "hybridnav/learning/training/task_evaluation.hpp"

namespace hybridnav::compose {

/// \brief Settings of the laser-navigation study's experiments (asynchronous PPO with a
/// worker per task, against DDPG with the global path's local target and end-to-end DDPG).
struct LaserStudyConfig {
  std::filesystem::path config_dir = "data/configs";  ///< laser_{e2e,addpg,appo}_office.yaml ...
  std::filesystem::path out_dir = "out/laser-nav";    ///< trained policies and their logs
  int episodes = 50;                                  ///< evaluation episodes per task
  bool retrain = false;    ///< train even when out_dir already holds the method's policy
  std::int64_t steps = 0;  ///< training steps of every method (0: its config's)
  void validate() const;
};

/// \brief One method's per-task evaluation.
struct MethodTasks {
  std::string method;  ///< e2e, addpg, appo (or appo-init, appo-scratch in the transfer)
  std::filesystem::path policy;
  double train_seconds = 0.0;  ///< 0 when the policy was already there
  std::vector<learning::TaskEvaluation> tasks;
};

/// \brief The policy of `method` ("e2e", "addpg", "appo") for `scene` ("office",
/// "warehouse"): trained from config_dir/laser_<method>_<scene>.yaml into out_dir unless it is
/// there already (or retrain); `init` fine-tunes from another policy.
MethodTasks trainedMethod(const LaserStudyConfig& config, const std::string& method,
                          const std::string& scene, const std::filesystem::path& init = {},
                          const std::string& name = "");

/// \brief End-to-end, ADDPG and APPO on the four office tasks, evaluated task by task with
/// `overrides` merged into the env block ("" = the tasks as trained; the hard mode and the
/// unseen obstacles pass theirs).
std::vector<MethodTasks> laserTasksStudy(const LaserStudyConfig& config,
                                         const std::string& overrides,
                                         const StudyProgress& progress = {});

/// \brief The transfer experiment: APPO on the warehouse tasks from the office policy and
/// from scratch (methods appo-init and appo-scratch; their training logs are
/// out_dir/<method>_warehouse.csv, drawn by bench::drawLaserTransfer).
std::vector<MethodTasks> laserTransferStudy(const LaserStudyConfig& config,
                                            const StudyProgress& progress = {});

}  // namespace hybridnav::compose
