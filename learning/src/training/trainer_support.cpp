// Shared trainer pieces: CSV log, episode window, environments and local rollouts.
#include "training/trainer_support.hpp"

#include "training/checkpoint_io.hpp"

#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"

namespace hybridnav::learning::detail {

using core::InputError;

std::string csvCell(std::optional<double> v) {
  if (!v) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", *v);
  return buf;
}

CsvLog::CsvLog(const std::filesystem::path& path, std::string header, std::int64_t resumed_step) {
  if (path.empty()) return;
  core::removeStaleTemporaries(path);
  std::string kept = header + "\n";
  if (resumed_step > 0 && std::filesystem::exists(path)) {
    std::string text = core::readFile(path);
    text.erase(text.find_last_of('\n') + 1);  // a row cut off by a kill has no newline
    std::istringstream in(text);
    std::string line;
    if (std::getline(in, line) && line == header) {
      while (std::getline(in, line)) {
        const std::int64_t step = std::atoll(line.c_str());
        if (step > resumed_step || line.empty()) continue;
        kept += line + "\n";
        last_step_ = step;
      }
    }
  }
  core::writeFileAtomic(path, kept);
  out_.open(path, std::ios::app);
  if (!out_) throw InputError(path.string() + ": cannot append to the training log");
}

void CsvLog::row(const std::vector<std::string>& cells) {
  if (!out_.is_open() || cells.empty()) return;
  // At most one row per step: resuming a finished run reports its last step again.
  const std::int64_t step = std::atoll(cells.front().c_str());
  if (step <= last_step_) return;
  last_step_ = step;
  for (std::size_t i = 0; i < cells.size(); ++i) out_ << (i ? "," : "") << cells[i];
  out_ << '\n';
  out_.flush();
}

void fillWindow(const EpisodeWindow& window, TrainerStatus& s) {
  if (window.empty()) return;
  const EpisodeWindow::Stats w = window.stats();
  s.mean_return = w.mean_return;
  s.success_rate = w.success_rate;
  s.collision_rate = w.collision_rate;
  s.timeout_rate = w.timeout_rate;
}

const TrainingConfig& validated(const TrainingConfig& config) {
  try {
    config.validate();
  } catch (const InputError& e) {
    if (config.source.empty()) throw;
    throw InputError(config.source + ": " + e.what());
  }
  return config;
}

EnvironmentHandle buildEnvironment(const TrainingConfig& config) {
  try {
    return makeEnvironment(config.env_yaml, config.base_dir);
  } catch (const InputError& e) {
    throw InputError((config.source.empty() ? std::string("config") : config.source) + ": " +
                     e.what());
  }
}

EnvironmentHandle& checkedHandle(EnvironmentHandle& env) {
  if (!env.eval) throw InputError("trainer: the environment handle is incomplete");
  return env;
}

std::unique_ptr<Rollouts> localRollouts(EnvironmentHandle& env, const TrainerConfig& trainer,
                                        nn::WorkerPool* pool) {
  if (!env.train) throw InputError("trainer: the environment handle is incomplete");
  std::vector<std::unique_ptr<Environment>> envs;
  envs.push_back(std::move(env.train));
  if (trainer.envs > 1 && !env.make_train)
    throw InputError("trainer.envs = " + std::to_string(trainer.envs) +
                     " needs an environment that can be copied (EnvironmentHandle::make_train)");
  for (int e = 1; e < trainer.envs; ++e) envs.push_back(env.make_train());
  return std::make_unique<LocalRollouts>(std::move(envs), pool);
}

std::vector<core::Rng> slotStreams(core::Rng& seeds, int envs) {
  std::vector<core::Rng> streams;
  streams.emplace_back(seeds.fork());
  core::Rng further(seeds.fork());
  for (int e = 1; e < envs; ++e) streams.emplace_back(further.fork());
  return streams;
}

void fillTiming(TrainerStatus& s, double interval_s, std::int64_t interval_steps,
                double elapsed_s) {
  s.steps_per_s = interval_s > 0.0 ? double(interval_steps) / interval_s : 0.0;
  s.eta_s = s.steps_per_s > 0.0
                ? double(std::max<std::int64_t>(0, s.total_steps - s.step)) / s.steps_per_s
                : 0.0;
  s.elapsed_s = elapsed_s;
}

void fillPpoLosses(const PpoLossSums& sums, TrainerStatus& s) {
  if (sums.updates <= 0) return;
  const double u = double(sums.updates);
  s.actor_loss = sums.policy_loss / u;
  s.critic_loss = sums.value_loss / u;
  s.entropy = sums.entropy / u;
  s.approx_kl = sums.approx_kl / u;
  s.clip_fraction = sums.clip_fraction / u;
}

TrainerResult runTrainingLoop(const TrainerConfig& tc, std::string csv_header,
                              const LoopHooks& hooks, const ProgressCallback& progress) {
  const auto start = std::chrono::steady_clock::now();
  if (!tc.checkpoint.empty()) core::removeStaleTemporaries(tc.checkpoint);
  CsvLog log(tc.log, std::move(csv_header), hooks.step());
  auto interval_start = start;
  std::int64_t interval_first = hooks.step();
  std::optional<Evaluation> final_eval;
  const auto report = [&](std::optional<Evaluation> evaluation, double interval_s) {
    const TrainerStatus s = hooks.status(std::move(evaluation), interval_s,
                                         hooks.step() - interval_first, secondsSince(start));
    log.row(hooks.csv_row(s));
    if (progress) progress(s);
    hooks.after_report();
    interval_start = std::chrono::steady_clock::now();
    interval_first = hooks.step();
  };
  while (hooks.step() < tc.steps) {
    const std::int64_t before = hooks.step();
    hooks.iterate();
    const std::int64_t now = hooks.step();
    const bool last = now >= tc.steps;
    const double interval_s = secondsSince(interval_start);
    std::optional<Evaluation> evaluation;
    if (last || reached(before, now, tc.eval_every)) evaluation = hooks.evaluate();
    if (last) final_eval = evaluation;
    if (evaluation || reached(before, now, tc.log_every)) report(std::move(evaluation), interval_s);
    if (!tc.checkpoint.empty() && (last || reached(before, now, tc.checkpoint_every)))
      hooks.save_checkpoint(tc.checkpoint);
  }
  if (!final_eval) {
    final_eval = hooks.evaluate();
    report(final_eval, 0.0);
  }
  TrainerResult result;
  result.final_eval = *final_eval;
  result.steps = hooks.step();
  hooks.counts(result);
  result.seconds = secondsSince(start);
  return result;
}

void addRunState(nn::SafeTensors& st, const Environment& eval, const EpisodeWindow& window) {
  const std::string eval_state = eval.persistentState();
  st.add<std::uint8_t>("trainer.eval_env_state", {static_cast<std::int64_t>(eval_state.size())},
                       bytesOf(eval_state));
  std::vector<double> returns;
  std::vector<std::uint8_t> outcomes;
  for (const FinishedEpisode& f : window.episodes()) {
    returns.push_back(f.episode_return);
    outcomes.push_back(static_cast<std::uint8_t>(f.outcome));
  }
  st.add<double>("stats.returns", {static_cast<std::int64_t>(returns.size())}, returns);
  st.add<std::uint8_t>("stats.outcomes", {static_cast<std::int64_t>(outcomes.size())}, outcomes);
}

void readRunState(const nn::SafeTensors& st, const std::string& where, Environment& eval,
                  EpisodeWindow& window) {
  try {
    eval.restorePersistentState(stringOf(st.readAny<std::uint8_t>("trainer.eval_env_state")));
  } catch (const core::InputError& e) {
    throw core::InputError(where + ": " + e.what());
  }
  const std::vector<double> returns = st.readAny<double>("stats.returns");
  const std::vector<std::uint8_t> outcomes =
      st.read<std::uint8_t>("stats.outcomes", {static_cast<std::int64_t>(returns.size())});
  std::deque<FinishedEpisode> episodes;
  for (std::size_t i = 0; i < returns.size(); ++i) {
    if (outcomes[i] > static_cast<std::uint8_t>(EpisodeOutcome::Other))
      throw core::InputError(where + ": tensor 'stats.outcomes' holds an unknown outcome");
    episodes.push_back({returns[i], static_cast<EpisodeOutcome>(outcomes[i])});
  }
  window.assign(std::move(episodes));
}

std::vector<std::string> statusRow(const TrainerStatus& s, std::vector<std::string> middle) {
  const auto rate = [&](double v) { return s.mean_return ? std::optional(v) : std::nullopt; };
  std::vector<std::string> row{std::to_string(s.step), csvCell(s.mean_return),
                               csvCell(rate(s.success_rate)), csvCell(rate(s.collision_rate)),
                               csvCell(rate(s.timeout_rate))};
  for (std::string& cell : middle) row.push_back(std::move(cell));
  row.push_back(csvCell(s.steps_per_s));
  row.push_back(csvCell(s.evaluation ? std::optional(s.evaluation->mean_return) : std::nullopt));
  row.push_back(csvCell(s.evaluation ? std::optional(s.evaluation->success_rate) : std::nullopt));
  return row;
}

}  // namespace hybridnav::learning::detail
