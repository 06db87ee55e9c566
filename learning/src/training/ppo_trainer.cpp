// PpoTrainer: lock-step rollouts, GAE, minibatch epochs, evaluation, log and checkpoints.
#include "hybridnav/learning/training/ppo_trainer.hpp"

#include "hybridnav/learning/training/appo_trainer.hpp"

#include <algorithm>
#include <cstring>
#include <numeric>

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
  std::optional<double> eval_return, eval_success;
  if (s.evaluation) {
    eval_return = s.evaluation->mean_return;
    eval_success = s.evaluation->success_rate;
  }
  const auto rate = [&](double v) { return s.mean_return ? std::optional(v) : std::nullopt; };
  return {std::to_string(s.step),
          csvCell(s.mean_return),
          csvCell(rate(s.success_rate)),
          csvCell(rate(s.collision_rate)),
          csvCell(rate(s.timeout_rate)),
          csvCell(s.mean_q),
          csvCell(s.actor_loss),
          csvCell(s.critic_loss),
          csvCell(s.entropy),
          csvCell(s.approx_kl),
          csvCell(s.clip_fraction),
          csvCell(s.steps_per_s),
          csvCell(eval_return),
          csvCell(eval_success)};
}

const TrainingConfig& ppoOnly(const TrainingConfig& config) {
  if (config.algorithm == Algorithm::Td3)
    throw InputError(config.source + ": PpoTrainer needs a ppo: configuration");
  return detail::validated(config);
}

/// Fisher-Yates with the agent's generator: the minibatch order of an epoch.
std::vector<Eigen::Index> permutation(Eigen::Index n, core::Rng& rng) {
  std::vector<Eigen::Index> p(static_cast<std::size_t>(n));
  std::iota(p.begin(), p.end(), Eigen::Index(0));
  for (Eigen::Index i = n - 1; i > 0; --i)
    std::swap(p[static_cast<std::size_t>(i)],
              p[static_cast<std::size_t>(rng.uniformIndex(static_cast<std::uint64_t>(i + 1)))]);
  return p;
}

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
  const Eigen::Index n = obs_.cols();
  const Eigen::RowVectorXf adv = gaeAdvantages(rewards_, values_, next_values_, ended_,
                                               slots_.size(), pc.gamma, pc.gae_lambda);
  const Eigen::RowVectorXf returns = adv + values_;
  log_sums_.value += values_.mean();
  ++log_sums_.iterations;
  if (pc.anneal_lr)
    agent_.setLearningRate(pc.learning_rate *
                           std::max(0.0, 1.0 - double(step_) / double(config_.trainer.steps)));
  PpoBatch mb;
  for (int epoch = 0; epoch < pc.epochs; ++epoch) {
    const std::vector<Eigen::Index> order = permutation(n, agent_.rng());
    for (Eigen::Index start = 0; start < n; start += pc.minibatch_size) {
      const Eigen::Index m = std::min<Eigen::Index>(pc.minibatch_size, n - start);
      mb.obs.resize(obs_.rows(), m);
      mb.actions.resize(actions_.rows(), m);
      mb.log_prob.resize(m);
      mb.advantages.resize(m);
      mb.returns.resize(m);
      mb.values.resize(m);
      for (Eigen::Index j = 0; j < m; ++j) {
        const Eigen::Index i = order[static_cast<std::size_t>(start + j)];
        mb.obs.col(j) = obs_.col(i);
        mb.actions.col(j) = actions_.col(i);
        mb.log_prob[j] = log_prob_[i];
        mb.advantages[j] = adv[i];
        mb.returns[j] = returns[i];
        mb.values[j] = values_[i];
      }
      const PpoLossInfo info = agent_.update(mb);
      if (!info.applied) return;  // target_kl reached: this iteration's update ends
      log_sums_.policy_loss += info.policy_loss;
      log_sums_.value_loss += info.value_loss;
      log_sums_.entropy += info.entropy;
      log_sums_.approx_kl += info.approx_kl;
      log_sums_.clip_fraction += info.clip_fraction;
      ++log_sums_.updates;
    }
  }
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
  if (log_sums_.updates > 0) {
    const double u = double(log_sums_.updates);
    s.actor_loss = log_sums_.policy_loss / u;
    s.critic_loss = log_sums_.value_loss / u;
    s.entropy = log_sums_.entropy / u;
    s.approx_kl = log_sums_.approx_kl / u;
    s.clip_fraction = log_sums_.clip_fraction / u;
  }
  s.evaluation = std::move(evaluation);
  return s;
}

TrainerResult PpoTrainer::run(const ProgressCallback& progress) {
  const auto start = std::chrono::steady_clock::now();
  const TrainerConfig& tc = config_.trainer;
  if (!tc.checkpoint.empty()) core::removeStaleTemporaries(tc.checkpoint);
  detail::CsvLog log(tc.log, kCsvHeader, step_);
  auto interval_start = start;
  std::int64_t interval_first = step_;
  std::optional<Evaluation> final_eval;
  const auto evaluateNow = [&] {
    return evaluate(agent_.actor(), *env_.eval, tc.eval_episodes, tc.eval_seed);
  };
  const auto report = [&](std::optional<Evaluation> evaluation, double interval_s) {
    TrainerStatus s = status(std::move(evaluation), interval_s, step_ - interval_first,
                             detail::secondsSince(start));
    log.row(csvRow(s));
    if (progress) progress(s);
    log_sums_ = {};
    interval_start = std::chrono::steady_clock::now();
    interval_first = step_;
  };
  while (step_ < tc.steps) {
    const std::int64_t before = step_;
    collect();
    learn();
    ++iterations_;
    const bool last = step_ >= tc.steps;
    const double interval_s = detail::secondsSince(interval_start);
    std::optional<Evaluation> evaluation;
    if (last || detail::reached(before, step_, tc.eval_every)) evaluation = evaluateNow();
    if (last) final_eval = evaluation;
    if (evaluation || detail::reached(before, step_, tc.log_every))
      report(std::move(evaluation), interval_s);
    if (!tc.checkpoint.empty() && (last || detail::reached(before, step_, tc.checkpoint_every)))
      saveCheckpoint(tc.checkpoint);
  }
  if (!final_eval) {
    final_eval = evaluateNow();
    report(final_eval, 0.0);
  }
  TrainerResult result;
  result.final_eval = *final_eval;
  result.steps = step_;
  result.updates = agent_.updates();
  result.episodes = episodes_;
  result.seconds = detail::secondsSince(start);
  return result;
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
  const std::string eval_state = env_.eval->persistentState();
  st.add<std::uint8_t>("trainer.eval_env_state", {static_cast<std::int64_t>(eval_state.size())},
                       detail::bytesOf(eval_state));
  std::vector<double> returns;
  std::vector<std::uint8_t> outcomes;
  for (const FinishedEpisode& f : window_.episodes()) {
    returns.push_back(f.episode_return);
    outcomes.push_back(static_cast<std::uint8_t>(f.outcome));
  }
  st.add<double>("stats.returns", {static_cast<std::int64_t>(returns.size())}, returns);
  st.add<std::uint8_t>("stats.outcomes", {static_cast<std::int64_t>(outcomes.size())}, outcomes);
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
  if (st.metadataValue("kind") != "checkpoint" || st.metadataValue("algorithm") != "ppo")
    throw InputError(where + ": not a PPO training checkpoint");
  detail::requireSameJson(st.requireMetadata("spec"), env_.spec_json, where, "environment", "spec",
                          "checkpoint", "environment");
  detail::requireSameJson(st.requireMetadata("ppo"), ppoConfigJson(config_.ppo), where,
                          "ppo configuration", "ppo", "checkpoint", "config");
  detail::readPpoAgent(st, agent_);
  step_ = detail::readScalar<std::int64_t>(st, "trainer.step");
  episodes_ = detail::readScalar<std::int64_t>(st, "trainer.episodes");
  iterations_ = detail::readScalar<std::int64_t>(st, "trainer.iterations");
  try {
    env_.eval->restorePersistentState(
        detail::stringOf(st.readAny<std::uint8_t>("trainer.eval_env_state")));
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
  slots_.restore(st, agent_.observationDim(), agent_.actionDim());
  const std::vector<double> returns = st.readAny<double>("stats.returns");
  const std::vector<std::uint8_t> outcomes =
      st.read<std::uint8_t>("stats.outcomes", {static_cast<std::int64_t>(returns.size())});
  std::deque<FinishedEpisode> window;
  for (std::size_t i = 0; i < returns.size(); ++i) {
    if (outcomes[i] > static_cast<std::uint8_t>(EpisodeOutcome::Other))
      throw InputError(where + ": tensor 'stats.outcomes' holds an unknown outcome");
    window.push_back({returns[i], static_cast<EpisodeOutcome>(outcomes[i])});
  }
  window_.assign(std::move(window));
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

std::unique_ptr<TrainingRun> makeTrainingRun(const TrainingConfig& config,
                                             std::unique_ptr<Rollouts> rollouts) {
  detail::validated(config);
  EnvironmentHandle env = detail::buildEnvironment(config);
  switch (config.algorithm) {
    case Algorithm::Td3:
      return std::make_unique<Td3Trainer>(config, std::move(env), std::move(rollouts));
    case Algorithm::Ppo:
      return std::make_unique<PpoTrainer>(config, std::move(env), std::move(rollouts));
    case Algorithm::Appo:
      if (rollouts)
        throw InputError(config.source + ": asynchronous PPO runs its workers on threads");
      return std::make_unique<AppoTrainer>(config, std::move(env));
  }
  throw InputError(config.source + ": unknown algorithm");
}

}  // namespace hybridnav::learning
