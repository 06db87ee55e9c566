#pragma once

#include <filesystem>
#include <string>

#include "hybridnav/learning/trainer.hpp"

namespace hybridnav::learning {

/// \brief Reads a training config YAML file:
///
///     td3:      every Td3Config field by name (actor_hidden, gamma, buffer_size, ...) and an
///               optional encoder {channels, bins, stages: [{out_channels, kernel, stride}],
///               activation: relu | leaky_relu | tanh | identity}
///     trainer:  TrainerConfig fields (steps, eval_every, eval_episodes, eval_seed,
///               checkpoint_every, checkpoint, log, log_every, stats_window,
///               actor_freeze_updates, seed)
///     env:      the environment block, passed as YAML text to makeEnvironment
///     description: free text (optional)
///
/// Missing fields keep their defaults. Relative paths (trainer.checkpoint, trainer.log, and
/// those inside env) resolve against the config file's folder. Unknown keys, wrong types,
/// out-of-range values and sizes beyond limits.hpp (requireTrainingBudget) are InputErrors
/// naming the file and the key.
TrainingConfig loadTrainingConfig(const std::filesystem::path& path);

/// \brief The same from YAML text; `source` names it in messages.
TrainingConfig parseTrainingConfig(const std::string& yaml, const std::string& source,
                                   const std::filesystem::path& base_dir);

/// \brief Throws InputError naming the field when the config asks for more than limits.hpp
/// allows: steps, evaluation episodes, statistics window, and the networks and replay buffer
/// sized by the env: block's observation (requireNetworkBudget).
void requireTrainingBudget(const TrainingConfig& config);

/// \brief The configuration of `hybridnav train --env pendulum`: RL Zoo's TD3 hyperparameters
/// for Pendulum-v1 (pendulumZooConfig()), 20000 steps, 10 evaluation episodes every 5000 steps.
TrainingConfig pendulumTrainingConfig();

/// \brief All Td3Config fields as a JSON object (stored in policies and checkpoints).
std::string td3ConfigJson(const Td3Config& config);
/// \brief {"td3": {...}, "trainer": {...}, "env": "<env YAML>"}.
std::string trainingConfigJson(const TrainingConfig& config);

}  // namespace hybridnav::learning
