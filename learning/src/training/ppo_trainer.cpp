// PpoTrainer: lock-step rollouts, GAE, minibatch epochs, evaluation, log and checkpoints.
#include "hybridnav/learning/training/ppo_trainer.hpp"
#include <algorithm>
#include <cstring>

#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/policy.hpp"
#include "hybridnav/learning/training/train_config.hpp"
#include "hybridnav/nn/json.hpp"
#include "hybridnav/nn/network_io.hpp"
#include "hybridnav/nn/safetensors.hpp"
#include "training/checkpoint_io.hpp"
#include "training/ppo_checkpoint.hpp"
#include "training/trainer_support.hpp"

namespace hybridnav::learning {

using core::InputError;

namespace {

constexpr const char* kCsvHeader =
    "step,episode_return,success_rate,collision_rate,timeout_rate,mean_value,policy_loss,"
    "value_loss,entropy,approx_kl,clip_fraction,steps_per_s,eval_return,eval_success";

std::vector<std::string> csvRow(const TrainerStatus& s) {
  using detail::csvCell;
  return detail::statusRow(s, {csvCell(s.mean_q), csvCell(s.actor_loss), csvCell(s.critic_loss),
                               csvCell(s.entropy), csvCell(s.approx_kl), csvCell(s.clip_fraction)});
}

const TrainingConfig& ppoOnly(const TrainingConfig& config) {
  if (config.algorithm == Algorithm::Td3)
    throw InputError(config.source + ": PpoTrainer needs a ppo: configuration");
  return detail::validated(config);
}

/// Fisher-Yates with the agent's generator: the minibatch order of an epoch.

}  // namespace

PpoTrainer::PpoTrainer(const TrainingConfig& config)
    : PpoTrainer(ppoOnly(config), detail::buildEnvironment(config), nullptr,
                 core::Rng(config.trainer.seed)) {}

PpoTrainer::PpoTrainer(const TrainingConfig& config, EnvironmentHandle env)
    : PpoTrainer(ppoOnly(config), std::move(env), nullptr, core::Rng(config.trainer.seed)) {}

PpoTrainer::PpoTrainer(const TrainingConfig& config, EnvironmentHandle env,
                       std::unique_ptr<Rollouts> rollouts)
    : PpoTrainer(ppoOnly(config), std::move(env), std::move(rollouts),
                 core::Rng(config.trainer.seed)) {}

PpoTrainer::~PpoTrainer() = default;

// Seed streams in member order: agent (initialisation, sampling, minibatch order), then the
// rollout slots' episode seeds.
PpoTrainer::PpoTrainer(const TrainingConfig& config, EnvironmentHandle env,
                       std::unique_ptr<Rollouts> rollouts, core::Rng seeds)
    : config_(config),
      env_(std::move(detail::checkedHandle(env))),
      pool_(std::make_unique<nn::WorkerPool>(config_.trainer.workers)),
      rollouts_(rollouts ? std::move(rollouts)
                         : detail::localRollouts(env_, config_.trainer, pool_.get())),
      agent_(rollouts_->observationDim(), rollouts_->actionDim(), config_.ppo, seeds.fork()),
      slots_(*rollouts_, detail::slotStreams(seeds, config_.trainer.envs)),
      window_(config_.trainer.stats_window) {
  if (env_.eval->observationDim() != agent_.observationDim() ||
      env_.eval->actionDim() != agent_.actionDim())
    throw InputError("trainer: the evaluation environment's dimensions differ from training");
  slots_.startFresh();
}

void PpoTrainer::collect() {
  const int envs = slots_.size(), steps = config_.ppo.steps_per_env;
  const Eigen::Index n = Eigen::Index(envs) * steps;
  const int obs_dim = agent_.observationDim(), act_dim = agent_.actionDim();
  obs_.resize(obs_dim, n);
  actions_.resize(act_dim, n);
  log_prob_.resize(n);
  values_.resize(n);
  rewards_.resize(n);
  next_values_.setZero(n);
  ended_.assign(static_cast<std::size_t>(n), 0);
  Eigen::MatrixXf round_obs(obs_dim, envs), round_actions, final_obs(obs_dim, envs);
  Eigen::RowVectorXf round_logp, round_values;
  std::vector<SlotRequest> requests(static_cast<std::size_t>(envs));
  std::vector<SlotReply> replies;
  std::vector<Eigen::Index> truncated;
  for (int t = 0; t < steps; ++t) {
    for (int e = 0; e < envs; ++e) round_obs.col(e) = slots_.obs(e);
    agent_.sample(round_obs, round_actions, round_logp, round_values);
    for (int e = 0; e < envs; ++e)
      requests[e] = slots_.request(e, round_actions.col(e).cwiseMax(-1.0f).cwiseMin(1.0f));
    rollouts_->step(requests, replies);
    truncated.clear();
    for (int e = 0; e < envs; ++e) {
      const Eigen::Index i = Eigen::Index(t) * envs + e;
      obs_.col(i) = round_obs.col(e);
      actions_.col(i) = round_actions.col(e);
      log_prob_[i] = round_logp[e];
      values_[i] = round_values[e];
      const StepResult& s = replies[e].step;
      rewards_[i] = static_cast<float>(s.reward);
      ended_[static_cast<std::size_t>(i)] = s.terminated || s.truncated;
      if (s.truncated && !s.terminated) {  // a time limit: bootstrap from the final state
        final_obs.col(static_cast<Eigen::Index>(truncated.size())) = s.obs;
        truncated.push_back(i);
      }
      ++step_;
      if (const auto done = slots_.book(e, requests[e], replies[e])) {
        window_.push(*done);
        ++episodes_;
      }
    }
    if (!truncated.empty()) {
      const Eigen::RowVectorXf v =
          agent_.value(final_obs.leftCols(static_cast<Eigen::Index>(truncated.size())));
      for (std::size_t k = 0; k < truncated.size(); ++k) next_values_[truncated[k]] = v[k];
    }
  }
  // Non-final steps bootstrap from the next round's value, the last round from the current
  // observations.
  for (int e = 0; e < envs; ++e) round_obs.col(e) = slots_.obs(e);
  const Eigen::RowVectorXf last = agent_.value(round_obs);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (ended_[static_cast<std::size_t>(i)]) continue;
    next_values_[i] = i + envs < n ? values_[i + envs] : last[i % envs];
  }
}

void PpoTrainer::learn() {
  const PpoConfig& pc = config_.ppo;
  PpoBatch batch;
  batch.advantages = gaeAdvantages(rewards_, values_, next_values_, ended_, slots_.size(), pc.gamma,
                                   pc.gae_lambda);
  batch.returns = batch.advantages + values_;
  log_sums_.value += values_.mean();
  ++log_sums_.iterations;
  if (pc.anneal_lr)
    agent_.setLearningRate(pc.learning_rate *
                           std::max(0.0, 1.0 - double(step_) / double(config_.trainer.steps)));
  batch.obs = obs_;
  batch.actions = actions_;
  batch.log_prob = log_prob_;
  batch.values = values_;
  ppoEpochs(agent_, batch, pc, log_sums_.losses);
}

TrainerStatus PpoTrainer::status(std::optional<Evaluation> evaluation, double interval_s,
                                 std::int64_t interval_steps, double elapsed_s) const {
  TrainerStatus s;
  s.step = step_;
  s.total_steps = config_.trainer.steps;
  s.episodes = episodes_;
  s.updates = agent_.updates();
  detail::fillTiming(s, interval_s, interval_steps, elapsed_s);
  detail::fillWindow(window_, s);
  if (log_sums_.iterations > 0) s.mean_q = log_sums_.value / double(log_sums_.iterations);
  detail::fillPpoLosses(log_sums_.losses, s);
  s.evaluation = std::move(evaluation);
  return s;
}

TrainerResult PpoTrainer::run(const ProgressCallback& progress) {
  const TrainerConfig& tc = config_.trainer;
  detail::LoopHooks hooks;
  hooks.iterate = [&] {
    collect();
    learn();
    ++iterations_;
  };
  hooks.step = [&] { return step_; };
  hooks.evaluate = [&] {
    return evaluate(agent_.actor(), *env_.eval, tc.eval_episodes, tc.eval_seed);
  };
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
  return detail::runTrainingLoop(tc, kCsvHeader, hooks, progress);
}

void PpoTrainer::savePolicy(const std::filesystem::path& path) const {
  learning::savePolicy(path, agent_.actor(), env_.spec_json, trainingConfigJson(config_),
                       env_.waypoints_json);
}

void PpoTrainer::saveCheckpoint(const std::filesystem::path& path) const {
  nn::SafeTensors st;
  detail::addPpoAgent(st, agent_);
  detail::addScalar<std::int64_t>(st, "trainer.step", step_);
  detail::addScalar<std::int64_t>(st, "trainer.episodes", episodes_);
  detail::addScalar<std::int64_t>(st, "trainer.iterations", iterations_);
  slots_.save(st);
  detail::addRunState(st, *env_.eval, window_);
  st.setMetadata("format", "pt");
  st.setMetadata("kind", "checkpoint");
  st.setMetadata("algorithm", "ppo");
  st.setMetadata("architecture", nn::architectureJson(agent_.actor()));
  st.setMetadata("critic_architecture", nn::architectureJson(agent_.critic()));
  st.setMetadata("spec", env_.spec_json);
  st.setMetadata("config", trainingConfigJson(config_));
  st.setMetadata("ppo", ppoConfigJson(config_.ppo));
  st.save(path);
}

void PpoTrainer::resume(const std::filesystem::path& path) {
  const nn::SafeTensors st = nn::SafeTensors::load(path);
  const std::string where = path.string();
  detail::requirePpoCheckpoint(st, where, "ppo", "a PPO", env_.spec_json,
                               ppoConfigJson(config_.ppo));
  detail::readPpoAgent(st, agent_);
  step_ = detail::readScalar<std::int64_t>(st, "trainer.step");
  episodes_ = detail::readScalar<std::int64_t>(st, "trainer.episodes");
  iterations_ = detail::readScalar<std::int64_t>(st, "trainer.iterations");
  detail::readRunState(st, where, *env_.eval, window_);
  slots_.restore(st, agent_.observationDim(), agent_.actionDim());
}

void PpoTrainer::init(const std::filesystem::path& path) {
  const std::string where = path.string();
  if (step_ != 0 || agent_.updates() != 0)
    throw InputError(where + ": init() must come before training starts");
  const LoadedPolicy policy = loadPolicy(path);
  requireSpec(policy, env_.spec_json);
  detail::requireSameJson(nn::architectureJson(policy.actor), nn::architectureJson(agent_.actor()),
                          where, "mean network (ppo.actor_hidden, ppo.activation)", "architecture",
                          "file", "config");
  agent_.actor().params() = policy.actor.params();
  if (policy.metadata.count("algorithm") && policy.metadata.at("algorithm") == "ppo" &&
      policy.metadata.count("kind") && policy.metadata.at("kind") == "checkpoint") {
    const nn::SafeTensors st = nn::SafeTensors::load(path);
    nn::readNetwork(st, "critic", agent_.critic());
    const auto act = static_cast<std::int64_t>(agent_.actionDim());
    const std::vector<float> log_std = st.read<float>("log_std", {act});
    agent_.logStd() = Eigen::Map<const Eigen::VectorXf>(log_std.data(), act);
  }
}

}  // namespace hybridnav::learning
