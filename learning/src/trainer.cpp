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

/// The CSV log: created with its header, or on resume cut back to the rows up to the resumed
/// step; then one appended and flushed row per report.
class CsvLog {
 public:
  CsvLog(const std::filesystem::path& path, std::int64_t resumed_step) {
    if (path.empty()) return;
    std::string kept = std::string(kCsvHeader) + "\n";
    if (resumed_step > 0 && std::filesystem::exists(path)) {
      std::istringstream in(world::readFile(path));
      std::string line;
      if (std::getline(in, line) && line == kCsvHeader) {
        while (std::getline(in, line)) {
          const std::int64_t step = std::atoll(line.c_str());
          if (step <= resumed_step && !line.empty()) kept += line + "\n";
        }
      }
    }
    world::writeFileAtomic(path, kept);
    out_.open(path, std::ios::app);
    if (!out_) throw InputError(path.string() + ": cannot append to the training log");
  }

  void row(const TrainerStatus& s) {
    if (!out_.is_open()) return;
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

constexpr int kMaxEnvs = 1024;
constexpr int kMaxWorkers = 256;

/// trainer.envs slots in this process: env.train first, then copies from env.make_train.
std::unique_ptr<Rollouts> localRollouts(EnvironmentHandle& env, const TrainerConfig& trainer,
                                        WorkerPool* pool) {
  if (!env.train) throw InputError("trainer: the environment handle is incomplete");
  std::vector<std::unique_ptr<Environment>> envs;
  envs.push_back(std::move(env.train));
  if (trainer.envs > 1 && !env.make_train)
    throw InputError("trainer.envs = " + std::to_string(trainer.envs) +
                     " needs an environment that can be copied (EnvironmentHandle::make_train)");
  for (int e = 1; e < trainer.envs; ++e) envs.push_back(env.make_train());
  return std::make_unique<LocalRollouts>(std::move(envs), pool);
}

EnvironmentHandle& checkedHandle(EnvironmentHandle& env) {
  if (!env.eval) throw InputError("trainer: the environment handle is incomplete");
  return env;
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
  requireAtLeast(envs, 1, "envs");
  requireAtLeast(workers, 1, "workers");
  if (envs > kMaxEnvs)
    throw InputError("trainer.envs must be <= " + std::to_string(kMaxEnvs) + ", got " +
                     std::to_string(envs));
  if (workers > kMaxWorkers)
    throw InputError("trainer.workers must be <= " + std::to_string(kMaxWorkers) + ", got " +
                     std::to_string(workers));
}

void TrainingConfig::validate() const {
  td3.validate();
  trainer.validate();
}

Trainer::Trainer(const TrainingConfig& config)
    : Trainer(validated(config), buildEnvironment(config), nullptr, seedStreams(config)) {}

Trainer::Trainer(const TrainingConfig& config, EnvironmentHandle env)
    : Trainer(validated(config), std::move(env), nullptr, seedStreams(config)) {}

Trainer::Trainer(const TrainingConfig& config, EnvironmentHandle env,
                 std::unique_ptr<Rollouts> rollouts)
    : Trainer(validated(config), std::move(env), std::move(rollouts), seedStreams(config)) {}

Trainer::~Trainer() = default;

// The seed streams are forked in member order: agent, minibatches, training episodes of slot
// 0, then one stream that the episode seeds of the further slots fork from.
Trainer::Trainer(const TrainingConfig& config, EnvironmentHandle env,
                 std::unique_ptr<Rollouts> rollouts, world::Rng seeds)
    : config_(config),
      env_(std::move(checkedHandle(env))),
      pool_(std::make_unique<WorkerPool>(config_.trainer.workers)),
      rollouts_(rollouts ? std::move(rollouts) : localRollouts(env_, config_.trainer, pool_.get())),
      agent_(rollouts_->observationDim(), rollouts_->actionDim(), config_.td3, seeds.fork()),
      buffer_(agent_.observationDim(), agent_.actionDim(), config_.td3.buffer_size),
      sample_rng_(seeds.fork()),
      slots_(*rollouts_, slotStreams(seeds, config_.trainer.envs)) {
  if (env_.eval->observationDim() != agent_.observationDim() ||
      env_.eval->actionDim() != agent_.actionDim())
    throw InputError("trainer: the evaluation environment's dimensions differ from training");
  if (rollouts_->slots() != config_.trainer.envs)
    throw InputError("trainer: the rollouts hold " + std::to_string(rollouts_->slots()) +
                     " slots, trainer.envs is " + std::to_string(config_.trainer.envs));
  slots_.startFresh();
}

/// Slot 0 draws from the third stream (as the one-environment loop did); the further slots
/// fork theirs from a fourth.
std::vector<world::Rng> Trainer::slotStreams(world::Rng& seeds, int envs) {
  std::vector<world::Rng> streams;
  streams.emplace_back(seeds.fork());
  world::Rng further(seeds.fork());
  for (int e = 1; e < envs; ++e) streams.emplace_back(further.fork());
  return streams;
}

void Trainer::updateOnce() {
  buffer_.sample(config_.td3.batch_size, sample_rng_, batch_);
  const std::int64_t freeze = from_policy_ ? config_.trainer.actor_freeze_updates : 0;
  const bool frozen = agent_.updates() < freeze;
  if (frozen) agent_.actorOptimizer().setLearningRate(0.0);
  const Td3UpdateInfo info = agent_.update(batch_, pool_.get());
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

/// Requests for the round's first `active` slots, in slot order: uniform actions during the
/// warm-up, else one batched actor forward plus exploration noise.
void Trainer::chooseActions(int active) {
  const int act = agent_.actionDim();
  round_obs_.resize(agent_.observationDim(), active);
  for (int e = 0; e < active; ++e) round_obs_.col(e) = slots_.obs(e);
  const bool any_policy = from_policy_ || step_ + active > config_.td3.warmup_steps;
  const Eigen::MatrixXf* policy = any_policy ? &agent_.actor().forward(round_obs_) : nullptr;
  const double sigma = agent_.explorationSigma(step_);
  requests_.resize(static_cast<std::size_t>(active));
  for (int e = 0; e < active; ++e) {
    Eigen::VectorXf action(act);
    if (!from_policy_ && step_ + e < config_.td3.warmup_steps) {
      action = agent_.randomAction();
    } else {
      for (int i = 0; i < act; ++i)
        action[i] = std::clamp((*policy)(i, e) + static_cast<float>(sigma * agent_.rng().normal()),
                               -1.0f, 1.0f);
    }
    requests_[e] = slots_.request(e, std::move(action));
  }
}

void Trainer::stepRound() {
  const int active = static_cast<int>(std::min<std::int64_t>(
      static_cast<std::int64_t>(slots_.size()), config_.trainer.steps - step_));
  chooseActions(active);
  rollouts_->step(requests_, replies_);
  for (int e = 0; e < active; ++e) {
    const SlotRequest& r = requests_[e];
    const StepResult& s = replies_[e].step;
    buffer_.add(slots_.obs(e), r.action, static_cast<float>(s.reward), s.obs, s.terminated,
                s.truncated);
    ++step_;
    if (const auto done = slots_.book(e, r, replies_[e])) {
      window_.push_back({done->episode_return, done->outcome});
      while (window_.size() > static_cast<std::size_t>(config_.trainer.stats_window))
        window_.pop_front();
      ++episodes_;
    }
    if (step_ > config_.td3.warmup_steps && step_ % config_.td3.train_freq == 0)
      for (int g = 0; g < config_.td3.gradient_steps; ++g) updateOnce();
  }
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

  // Evaluations, log rows and checkpoints fall at the end of the round in which the step
  // counter reaches a multiple of their period (every step with one environment).
  const auto reached = [&](std::int64_t before, std::int64_t every) {
    return every > 0 && step_ / every != before / every;
  };
  while (step_ < tc.steps) {
    const std::int64_t before = step_;
    stepRound();
    const bool last = step_ == tc.steps;
    const double interval_s = secondsSince(interval_start);
    std::optional<Evaluation> evaluation;
    if (last || reached(before, tc.eval_every)) evaluation = evaluateNow();
    if (last) final_eval = evaluation;
    if (evaluation || reached(before, tc.log_every)) report(std::move(evaluation), interval_s);
    if (!tc.checkpoint.empty() && (last || reached(before, tc.checkpoint_every)))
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
