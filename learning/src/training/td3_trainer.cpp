// The training loop: collection, updates, evaluation, statistics and the CSV log.
#include "hybridnav/learning/training/td3_trainer.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/limits.hpp"
#include "hybridnav/learning/policy.hpp"
#include "hybridnav/learning/training/train_config.hpp"
#include "training/trainer_support.hpp"

namespace hybridnav::learning {

using core::InputError;
using detail::buildEnvironment;
using detail::checkedHandle;
using detail::localRollouts;
using detail::validated;

namespace {

void requireAtLeast(std::int64_t value, std::int64_t lo, const char* field) {
  if (value < lo)
    throw InputError(std::string("trainer.") + field + " must be >= " + std::to_string(lo) +
                     ", got " + std::to_string(value));
}

constexpr const char* kCsvHeader =
    "step,episode_return,success_rate,collision_rate,timeout_rate,mean_q,actor_loss,critic_loss,"
    "steps_per_s,eval_return,eval_success";

std::vector<std::string> csvRow(const TrainerStatus& s) {
  using detail::csvCell;
  return detail::statusRow(s, {csvCell(s.mean_q), csvCell(s.actor_loss), csvCell(s.critic_loss)});
}

core::Rng seedStreams(const TrainingConfig& config) {
  return core::Rng(config.trainer.seed);
}

const TrainingConfig& td3Only(const TrainingConfig& config) {
  if (config.algorithm != Algorithm::Td3)
    throw InputError(config.source + ": the TD3 trainer needs a td3: configuration, this one is " +
                     algorithmName(config.algorithm));
  return validated(config);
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

const char* algorithmName(Algorithm a) {
  switch (a) {
    case Algorithm::Td3:
      return "td3";
    case Algorithm::Ppo:
      return "ppo";
    case Algorithm::Appo:
      return "appo";
  }
  return "td3";
}

void TrainingConfig::validate() const {
  if (algorithm == Algorithm::Td3)
    td3.validate();
  else
    ppo.validate();
  if (algorithm == Algorithm::Appo) appo.validate(trainer.envs);
  trainer.validate();
}

Td3Trainer::Td3Trainer(const TrainingConfig& config)
    : Td3Trainer(td3Only(config), buildEnvironment(config), nullptr, seedStreams(config)) {}

Td3Trainer::Td3Trainer(const TrainingConfig& config, EnvironmentHandle env)
    : Td3Trainer(td3Only(config), std::move(env), nullptr, seedStreams(config)) {}

Td3Trainer::Td3Trainer(const TrainingConfig& config, EnvironmentHandle env,
                       std::unique_ptr<Rollouts> rollouts)
    : Td3Trainer(td3Only(config), std::move(env), std::move(rollouts), seedStreams(config)) {}

Td3Trainer::~Td3Trainer() = default;

// The seed streams are forked in member order: agent, minibatches, training episodes of slot
// 0, then one stream that the episode seeds of the further slots fork from.
Td3Trainer::Td3Trainer(const TrainingConfig& config, EnvironmentHandle env,
                       std::unique_ptr<Rollouts> rollouts, core::Rng seeds)
    : config_(config),
      env_(std::move(checkedHandle(env))),
      pool_(std::make_unique<nn::WorkerPool>(config_.trainer.workers)),
      rollouts_(rollouts ? std::move(rollouts) : localRollouts(env_, config_.trainer, pool_.get())),
      agent_(rollouts_->observationDim(), rollouts_->actionDim(), config_.td3, seeds.fork()),
      buffer_(agent_.observationDim(), agent_.actionDim(), config_.td3.buffer_size),
      sample_rng_(seeds.fork()),
      slots_(*rollouts_, detail::slotStreams(seeds, config_.trainer.envs)),
      window_(config_.trainer.stats_window) {
  if (env_.eval->observationDim() != agent_.observationDim() ||
      env_.eval->actionDim() != agent_.actionDim())
    throw InputError("trainer: the evaluation environment's dimensions differ from training");
  if (rollouts_->slots() != config_.trainer.envs)
    throw InputError("trainer: the rollouts hold " + std::to_string(rollouts_->slots()) +
                     " slots, trainer.envs is " + std::to_string(config_.trainer.envs));
  slots_.startFresh();
}

void Td3Trainer::updateOnce() {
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
void Td3Trainer::chooseActions(int active) {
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

void Td3Trainer::stepRound() {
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
      window_.push(*done);
      ++episodes_;
    }
    if (step_ > config_.td3.warmup_steps && step_ % config_.td3.train_freq == 0)
      for (int g = 0; g < config_.td3.gradient_steps; ++g) updateOnce();
  }
}

Evaluation Td3Trainer::evaluateNow() {
  return evaluate(agent_.actor(), *env_.eval, config_.trainer.eval_episodes,
                  config_.trainer.eval_seed);
}

TrainerStatus Td3Trainer::status(std::optional<Evaluation> evaluation, double interval_s,
                                 std::int64_t interval_steps, double elapsed_s) const {
  TrainerStatus s;
  s.step = step_;
  s.total_steps = config_.trainer.steps;
  s.episodes = episodes_;
  s.updates = agent_.updates();
  detail::fillTiming(s, interval_s, interval_steps, elapsed_s);
  detail::fillWindow(window_, s);
  if (log_sums_.updates > 0) {
    s.mean_q = log_sums_.q / double(log_sums_.updates);
    s.critic_loss = log_sums_.critic_loss / double(log_sums_.updates);
  }
  if (log_sums_.actor_updates > 0)
    s.actor_loss = log_sums_.actor_loss / double(log_sums_.actor_updates);
  s.evaluation = std::move(evaluation);
  return s;
}

TrainerResult Td3Trainer::run(const ProgressCallback& progress) {
  detail::LoopHooks hooks;
  hooks.iterate = [&] { stepRound(); };
  hooks.step = [&] { return step_; };
  hooks.evaluate = [&] { return evaluateNow(); };
  hooks.status = [&](std::optional<Evaluation> e, double interval_s, std::int64_t steps,
                     double elapsed_s) {
    return status(std::move(e), interval_s, steps, elapsed_s);
  };
  hooks.csv_row = csvRow;
  hooks.after_report = [&] { log_sums_ = {}; };
  hooks.save_checkpoint = [&](const std::filesystem::path& p) { saveCheckpoint(p); };
  hooks.counts = [&](TrainerResult& r) {
    r.updates = agent_.updates();
    r.episodes = episodes_;
  };
  return detail::runTrainingLoop(config_.trainer, kCsvHeader, hooks, progress);
}

void Td3Trainer::savePolicy(const std::filesystem::path& path) const {
  learning::savePolicy(path, agent_.actor(), env_.spec_json, trainingConfigJson(config_),
                       env_.waypoints_json);
}

}  // namespace hybridnav::learning
