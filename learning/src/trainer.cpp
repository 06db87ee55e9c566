// The training loop: collection, updates, evaluation, statistics and the CSV log.
#include "hybridnav/learning/trainer.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "hybridnav/learning/policy.hpp"
#include "hybridnav/learning/train_config.hpp"
#include "hybridnav/world/atomic_file.hpp"
#include "hybridnav/world/error.hpp"

namespace hybridnav::learning {

using world::InputError;

namespace {

void requireAtLeast(std::int64_t value, std::int64_t lo, const char* field) {
  if (value < lo)
    throw InputError(std::string("trainer.") + field + " must be >= " + std::to_string(lo) +
                     ", got " + std::to_string(value));
}

double secondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

constexpr const char* kCsvHeader =
    "step,episode_return,success_rate,collision_rate,timeout_rate,mean_q,actor_loss,critic_loss,"
    "steps_per_s,eval_return,eval_success";

std::string cell(std::optional<double> v) {
  if (!v) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", *v);
  return buf;
}

/// The CSV log: created with its header, or on resume cut back to the complete rows up to the
/// resumed step; then one appended and flushed row per report, at most one per step (resuming
/// a finished run reports its final step again, which the log already holds).
class CsvLog {
 public:
  CsvLog(const std::filesystem::path& path, std::int64_t resumed_step) {
    if (path.empty()) return;
    std::string kept = std::string(kCsvHeader) + "\n";
    if (resumed_step > 0 && std::filesystem::exists(path)) {
      std::string text = world::readFile(path);
      text.erase(text.find_last_of('\n') + 1);  // a row cut off by a kill has no newline
      std::istringstream in(text);
      std::string line;
      if (std::getline(in, line) && line == kCsvHeader) {
        while (std::getline(in, line)) {
          const std::int64_t step = std::atoll(line.c_str());
          if (step > resumed_step || line.empty()) continue;
          kept += line + "\n";
          last_step_ = step;
        }
      }
    }
    world::writeFileAtomic(path, kept);
    out_.open(path, std::ios::app);
    if (!out_) throw InputError(path.string() + ": cannot append to the training log");
  }

  void row(const TrainerStatus& s) {
    if (!out_.is_open() || s.step <= last_step_) return;
    last_step_ = s.step;
    std::optional<double> eval_return, eval_success;
    if (s.evaluation) {
      eval_return = s.evaluation->mean_return;
      eval_success = s.evaluation->success_rate;
    }
    const bool any = s.mean_return.has_value();
    out_ << s.step << ',' << cell(s.mean_return) << ','
         << cell(any ? std::optional(s.success_rate) : std::nullopt) << ','
         << cell(any ? std::optional(s.collision_rate) : std::nullopt) << ','
         << cell(any ? std::optional(s.timeout_rate) : std::nullopt) << ',' << cell(s.mean_q) << ','
         << cell(s.actor_loss) << ',' << cell(s.critic_loss) << ',' << cell(s.steps_per_s) << ','
         << cell(eval_return) << ',' << cell(eval_success) << '\n';
    out_.flush();
  }

 private:
  std::ofstream out_;
  std::int64_t last_step_ = -1;  // step of the last row in the file
};

world::Rng seedStreams(const TrainingConfig& config) {
  return world::Rng(config.trainer.seed);
}

EnvironmentHandle buildEnvironment(const TrainingConfig& config) {
  try {
    return makeEnvironment(config.env_yaml, config.base_dir);
  } catch (const InputError& e) {
    throw InputError((config.source.empty() ? std::string("config") : config.source) + ": " +
                     e.what());
  }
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

int checkedDim(const EnvironmentHandle& env, bool observation) {
  if (!env.train || !env.eval) throw InputError("trainer: the environment handle is incomplete");
  return observation ? env.train->observationDim() : env.train->actionDim();
}

}  // namespace

void TrainerConfig::validate() const {
  requireAtLeast(steps, 1, "steps");
  requireAtLeast(eval_every, 0, "eval_every");
  requireAtLeast(eval_episodes, 1, "eval_episodes");
  if (eval_seed < kFirstHeldOutSeed)
    throw InputError("trainer.eval_seed must be >= " + std::to_string(kFirstHeldOutSeed) +
                     " (seeds below are training seeds), got " + std::to_string(eval_seed));
  requireAtLeast(checkpoint_every, 0, "checkpoint_every");
  requireAtLeast(log_every, 1, "log_every");
  requireAtLeast(stats_window, 1, "stats_window");
  requireAtLeast(actor_freeze_updates, 0, "actor_freeze_updates");
}

void TrainingConfig::validate() const {
  td3.validate();
  trainer.validate();
}

Trainer::Trainer(const TrainingConfig& config)
    : Trainer(validated(config), buildEnvironment(config), seedStreams(config)) {}

Trainer::Trainer(const TrainingConfig& config, EnvironmentHandle env)
    : Trainer(validated(config), std::move(env), seedStreams(config)) {}

// The seed streams are forked in member order: agent, minibatches, training episodes.
Trainer::Trainer(const TrainingConfig& config, EnvironmentHandle env, world::Rng seeds)
    : config_(config),
      env_(std::move(env)),
      agent_(checkedDim(env_, true), checkedDim(env_, false), config_.td3, seeds.fork()),
      buffer_(agent_.observationDim(), agent_.actionDim(), config_.td3.buffer_size),
      sample_rng_(seeds.fork()),
      episode_rng_(seeds.fork()) {
  if (env_.eval->observationDim() != agent_.observationDim() ||
      env_.eval->actionDim() != agent_.actionDim())
    throw InputError("trainer: the evaluation environment's dimensions differ from training");
  beginEpisode();
}

void Trainer::beginEpisode() {
  env_state_ = env_.train->persistentState();
  episode_seed_ = episode_rng_.uniformIndex(kFirstHeldOutSeed);
  obs_ = env_.train->reset(episode_seed_);
  episode_actions_.clear();
  episode_return_ = 0.0;
}

void Trainer::updateOnce() {
  buffer_.sample(config_.td3.batch_size, sample_rng_, batch_);
  const std::int64_t freeze = from_policy_ ? config_.trainer.actor_freeze_updates : 0;
  const bool frozen = agent_.updates() < freeze;
  if (frozen) agent_.actorOptimizer().setLearningRate(0.0);
  const Td3UpdateInfo info = agent_.update(batch_);
  if (frozen) {
    agent_.actorOptimizer().setLearningRate(config_.td3.actor_lr);
    if (agent_.updates() == freeze) {
      const auto n = agent_.actor().numParams();
      agent_.actorOptimizer().setState(Eigen::VectorXf::Zero(n), Eigen::VectorXf::Zero(n), 0);
    }
  }
  log_sums_.q += info.mean_q;
  log_sums_.critic_loss += info.critic_loss;
  ++log_sums_.updates;
  if (info.actor_loss) {
    log_sums_.actor_loss += *info.actor_loss;
    ++log_sums_.actor_updates;
  }
}

void Trainer::stepOnce() {
  const bool warm = step_ < config_.td3.warmup_steps;
  const Eigen::VectorXf action =
      warm && !from_policy_ ? agent_.randomAction() : agent_.explore(obs_, step_);
  StepResult s = env_.train->step(action);
  buffer_.add(obs_, action, static_cast<float>(s.reward), s.obs, s.terminated, s.truncated);
  episode_actions_.insert(episode_actions_.end(), action.data(), action.data() + action.size());
  episode_return_ += s.reward;
  ++step_;
  if (s.terminated || s.truncated) {
    window_.push_back({episode_return_, outcomeOf(s)});
    while (window_.size() > static_cast<std::size_t>(config_.trainer.stats_window))
      window_.pop_front();
    ++episodes_;
    beginEpisode();
  } else {
    obs_ = std::move(s.obs);
  }
  if (step_ > config_.td3.warmup_steps && step_ % config_.td3.train_freq == 0)
    for (int g = 0; g < config_.td3.gradient_steps; ++g) updateOnce();
}

Evaluation Trainer::evaluateNow() {
  return evaluate(agent_.actor(), *env_.eval, config_.trainer.eval_episodes,
                  config_.trainer.eval_seed);
}

TrainerStatus Trainer::status(std::optional<Evaluation> evaluation, double interval_s,
                              std::int64_t interval_steps, double elapsed_s) const {
  TrainerStatus s;
  s.step = step_;
  s.total_steps = config_.trainer.steps;
  s.episodes = episodes_;
  s.updates = agent_.updates();
  s.steps_per_s = interval_s > 0.0 ? double(interval_steps) / interval_s : 0.0;
  s.eta_s = s.steps_per_s > 0.0 ? double(s.total_steps - s.step) / s.steps_per_s : 0.0;
  s.elapsed_s = elapsed_s;
  if (!window_.empty()) {
    double sum = 0.0;
    int success = 0, collision = 0, timeout = 0;
    for (const Finished& f : window_) {
      sum += f.episode_return;
      success += f.outcome == EpisodeOutcome::Success;
      collision += f.outcome == EpisodeOutcome::Collision;
      timeout += f.outcome == EpisodeOutcome::Timeout;
    }
    const double n = double(window_.size());
    s.mean_return = sum / n;
    s.success_rate = success / n;
    s.collision_rate = collision / n;
    s.timeout_rate = timeout / n;
  }
  if (log_sums_.updates > 0) {
    s.mean_q = log_sums_.q / double(log_sums_.updates);
    s.critic_loss = log_sums_.critic_loss / double(log_sums_.updates);
  }
  if (log_sums_.actor_updates > 0)
    s.actor_loss = log_sums_.actor_loss / double(log_sums_.actor_updates);
  s.evaluation = std::move(evaluation);
  return s;
}

TrainerResult Trainer::run(const ProgressCallback& progress) {
  const auto start = std::chrono::steady_clock::now();
  const TrainerConfig& tc = config_.trainer;
  for (const std::filesystem::path& file : {tc.checkpoint, tc.log})
    if (!file.empty()) world::removeStaleTemporaries(file);
  CsvLog log(tc.log, step_);
  auto interval_start = start;
  std::int64_t interval_first = step_;
  std::optional<Evaluation> final_eval;

  // The rate covers training only: the interval ends before an evaluation.
  const auto report = [&](std::optional<Evaluation> evaluation, double interval_s) {
    const TrainerStatus s =
        status(std::move(evaluation), interval_s, step_ - interval_first, secondsSince(start));
    log.row(s);
    if (progress) progress(s);
    log_sums_ = {};
    interval_start = std::chrono::steady_clock::now();
    interval_first = step_;
  };

  while (step_ < tc.steps) {
    stepOnce();
    const bool last = step_ == tc.steps;
    const double interval_s = secondsSince(interval_start);
    std::optional<Evaluation> evaluation;
    if (last || (tc.eval_every > 0 && step_ % tc.eval_every == 0)) evaluation = evaluateNow();
    if (last) final_eval = evaluation;
    if (evaluation || step_ % tc.log_every == 0) report(std::move(evaluation), interval_s);
    if (!tc.checkpoint.empty() &&
        (last || (tc.checkpoint_every > 0 && step_ % tc.checkpoint_every == 0)))
      saveCheckpoint(tc.checkpoint);
  }
  if (!final_eval) {  // nothing left to train (e.g. resumed at the end)
    final_eval = evaluateNow();
    report(final_eval, 0.0);
  }
  TrainerResult result;
  result.final_eval = *final_eval;
  result.steps = step_;
  result.updates = agent_.updates();
  result.episodes = episodes_;
  result.seconds = secondsSince(start);
  return result;
}

void Trainer::savePolicy(const std::filesystem::path& path) const {
  learning::savePolicy(path, agent_, env_.spec_json, trainingConfigJson(config_));
}

}  // namespace hybridnav::learning
