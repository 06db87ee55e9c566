// Private: the pieces every trainer shares: the CSV log, the window of finished episodes,
// environment construction and in-process rollouts.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hybridnav/learning/algorithms/ppo.hpp"
#include "hybridnav/learning/buffers/rollouts.hpp"
#include "hybridnav/learning/envs/env_registry.hpp"
#include "hybridnav/learning/training/episode_slots.hpp"
#include "hybridnav/learning/training/td3_trainer.hpp"

namespace hybridnav::learning::detail {

inline double secondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// A CSV cell: %.6g, or empty.
std::string csvCell(std::optional<double> v);

/// The CSV log: created with its header, or on resume cut back to the complete rows up to the
/// resumed step (stale temporaries of it removed first); then one appended and flushed row per
/// report, at most one per step (the first cell). Nothing when the path is empty.
class CsvLog {
 public:
  CsvLog(const std::filesystem::path& path, std::string header, std::int64_t resumed_step);
  void row(const std::vector<std::string>& cells);

 private:
  std::ofstream out_;
  std::int64_t last_step_ = -1;  // step of the last row in the file
};

/// mean_return and the outcome rates of `s` from the window (unset / 0 while it is empty).
void fillWindow(const EpisodeWindow& window, TrainerStatus& s);

/// The config validated, with config.source in front of any message.
const TrainingConfig& validated(const TrainingConfig& config);
/// makeEnvironment of the config's env: block, config.source in front of any message.
EnvironmentHandle buildEnvironment(const TrainingConfig& config);
/// env with an evaluation environment, or InputError.
EnvironmentHandle& checkedHandle(EnvironmentHandle& env);
/// trainer.envs slots in this process: env.train first, then copies from env.make_train.
std::unique_ptr<Rollouts> localRollouts(EnvironmentHandle& env, const TrainerConfig& trainer,
                                        nn::WorkerPool* pool);
/// Seed streams of the rollout slots: slot 0 forks the next stream of `seeds`, the further
/// slots fork theirs from the one after.
std::vector<core::Rng> slotStreams(core::Rng& seeds, int envs);
/// Whether the step counter crossed a multiple of `every` going from `before` to `now`.
inline bool reached(std::int64_t before, std::int64_t now, std::int64_t every) {
  return every > 0 && now / every != before / every;
}
/// A CSV row of a report: step, episode return, success, collision and timeout rates (empty
/// while no episode finished), then the algorithm's `middle` cells, then steps_per_s,
/// eval_return and eval_success (empty when not evaluated).
std::vector<std::string> statusRow(const TrainerStatus& s, std::vector<std::string> middle);
/// The means of PPO's losses since the last report (nothing while no update ran).
void fillPpoLosses(const PpoLossSums& sums, TrainerStatus& s);
/// Timing fields of a report: rate over the interval, ETA, elapsed time.
void fillTiming(TrainerStatus& s, double interval_s, std::int64_t interval_steps, double elapsed_s);

/// What a trainer gives the shared run loop.
struct LoopHooks {
  std::function<void()> iterate;       ///< collect and learn once (advances step())
  std::function<std::int64_t()> step;  ///< environment steps so far
  std::function<Evaluation()> evaluate;
  /// A report's status from its evaluation, the interval's wall time and steps, and the run's.
  std::function<TrainerStatus(std::optional<Evaluation>, double, std::int64_t, double)> status;
  std::function<std::vector<std::string>(const TrainerStatus&)> csv_row;
  std::function<void()> after_report;  ///< clears what the report averaged
  std::function<void(const std::filesystem::path&)> save_checkpoint;
  std::function<void(TrainerResult&)> counts;  ///< the result's updates and episodes
};

/// The run loop every trainer shares (what Stable-Baselines3's learn() owns): `iterate` until
/// trainer.steps are done; after each iteration an evaluation when one is due (and after the
/// last), a CSV row and a progress report when evaluated or a log row is due, and a checkpoint
/// when one is due (each at the end of the iteration in which the step counter reaches a
/// multiple of its period); a final evaluation when no iteration ran (resumed at the end). The
/// interval's rate covers training only: it ends before the evaluation.
TrainerResult runTrainingLoop(const TrainerConfig& tc, std::string csv_header,
                              const LoopHooks& hooks, const ProgressCallback& progress);

/// The run's state beside the agent that every trainer's checkpoint holds: the evaluation
/// environment's persistent state and the window of finished episodes.
void addRunState(nn::SafeTensors& st, const Environment& eval, const EpisodeWindow& window);
/// Restores what addRunState() wrote; InputError prefixed with `where` on a bad tensor.
void readRunState(const nn::SafeTensors& st, const std::string& where, Environment& eval,
                  EpisodeWindow& window);

}  // namespace hybridnav::learning::detail
