#pragma once

#include <filesystem>
#include <string>

#include "hybridnav/learning/training/td3_trainer.hpp"

namespace hybridnav::learning {

/// \brief Reads a training config YAML file:
///
///     algorithm: td3 | ppo | appo (optional: td3 with a td3: block, ppo with a ppo: block)
///     td3:      every Td3Config field by name (actor_hidden, gamma, buffer_size, ...) and an
///               optional encoder {channels, bins, stages: [{out_channels, kernel, stride}],
///               activation: relu | leaky_relu | tanh | identity}
///     ppo:      every PpoConfig field by name (actor_hidden, steps_per_env, clip_range, ...),
///               activation tanh | relu
///     trainer:  TrainerConfig fields (steps, eval_every, eval_episodes, eval_seed,
///               checkpoint_every, checkpoint, log, log_every, stats_window,
///               actor_freeze_updates, seed)
///     env:      the environment block, passed as YAML text to makeEnvironment
///     description: free text (optional)
///
/// Missing fields keep their defaults. Relative paths (trainer.checkpoint, trainer.log, and
/// those inside env) resolve against the config file's folder. Unknown keys, wrong types,
/// out-of-range values and sizes beyond limits.hpp (training/budget.hpp) are InputErrors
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
/// \brief All PpoConfig fields as a JSON object.
std::string ppoConfigJson(const PpoConfig& config);
/// \brief "td3", "ppo" or "appo" as an Algorithm; InputError naming `where` otherwise.
Algorithm parseAlgorithm(const std::string& name, const std::string& where);
/// \brief `hybridnav train --env pendulum --algo ppo`: RL Zoo's PPO settings for Pendulum-v1
/// (4 copies x 1024 steps, gamma 0.9, lambda 0.95, 10 epochs, lr 1e-3, clip 0.2) without gSDE
/// (a plain Gaussian with a state-independent log std, initial std 1 action unit, step size
/// decaying linearly), 100000 steps, 50 evaluation episodes; data/configs/pendulum_ppo.yaml.
TrainingConfig pendulumPpoTrainingConfig();
/// \brief {"td3": {...}, "trainer": {...}, "env": "<env YAML>"}.
std::string trainingConfigJson(const TrainingConfig& config);

}  // namespace hybridnav::learning
