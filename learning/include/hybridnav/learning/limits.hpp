#pragma once

#include <cstdint>

#include "hybridnav/nn/limits.hpp"

/// Upper bounds on the sizes, counts and iteration numbers of training configs, environments
/// and policy networks. Training configs are checked against them when parsed
/// (training/budget.hpp), before any network, replay buffer or scene pool is allocated; a
/// value beyond one is an InputError naming the field and the limit.
namespace hybridnav::learning {

// Widths, parameters and activations of a network: nn/limits.hpp.

/// \brief Critics of a TD3 agent (num_critics).
inline constexpr int kMaxCritics = 16;
/// \brief Transitions per gradient update (batch_size).
inline constexpr int kMaxBatchSize = 65'536;
/// \brief Memory of the replay buffer: buffer_size x (2 observations + action + reward) (4 GiB).
inline constexpr std::int64_t kMaxReplayBytes = std::int64_t{4} << 30;
/// \brief Gradient updates per round (gradient_steps) and environment steps between rounds.
inline constexpr int kMaxGradientSteps = 10'000;

/// \brief Rows of one observation.
inline constexpr int kMaxObservationDim = 1 << 16;
/// \brief Rows of one action.
inline constexpr int kMaxActionDim = 64;
/// \brief Stacked LiDAR frames of a navigation observation (env.observation.frames).
inline constexpr int kMaxFrames = 64;
/// \brief Steps of one navigation episode (env.max_steps).
inline constexpr int kMaxEpisodeSteps = 1'000'000;
/// \brief Layouts drawn per generated training scene (env.scene_pool).
inline constexpr int kMaxScenePool = 1'000;
/// \brief Episodes in the curriculum's success window (env.curriculum.window).
inline constexpr int kMaxCurriculumWindow = 100'000;

/// \brief Environment steps of a training run (trainer.steps, train --steps).
inline constexpr std::int64_t kMaxTrainSteps = 1'000'000'000;
/// \brief Episodes of one evaluation (trainer.eval_episodes, eval --episodes).
inline constexpr int kMaxEvalEpisodes = 1'000'000;
/// \brief Finished episodes in the running statistics (trainer.stats_window).
inline constexpr int kMaxStatsWindow = 1'000'000;

/// \brief Environment copies stepped in lock-step (trainer.envs).
inline constexpr int kMaxEnvs = 1'024;
/// \brief Threads of a training run (trainer.workers, train --workers).
inline constexpr int kMaxWorkers = 256;

}  // namespace hybridnav::learning
