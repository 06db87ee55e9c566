// AppoTrainer: per-task rollout workers on threads, the global rollout queue, the learner.
#include "hybridnav/learning/training/appo_trainer.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>

#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/policy.hpp"
#include "hybridnav/learning/training/train_config.hpp"
#include "hybridnav/nn/network_io.hpp"
#include "hybridnav/nn/safetensors.hpp"
#include "training/checkpoint_io.hpp"
#include "training/ppo_checkpoint.hpp"
#include "training/trainer_support.hpp"

namespace hybridnav::learning {

using core::InputError;

void AppoConfig::validate(int workers) const {
  if (min_segments < 0 || min_segments > workers)
    throw InputError("appo.min_segments must be in [0, trainer.envs = " + std::to_string(workers) +
                     "], got " + std::to_string(min_segments));
}

bool RolloutQueue::push(RolloutSegment segment) {
  {
    std::lock_guard lock(mutex_);
    if (closed_) return false;
    const int worker = segment.worker;
    lines_[worker].push_back(std::move(segment));
  }
  ready_.notify_all();
  return true;
}

std::optional<RolloutSegment> RolloutQueue::take(int worker) {
  std::unique_lock lock(mutex_);
  ready_.wait(lock, [&] { return closed_ || !lines_[worker].empty(); });
  if (closed_) return std::nullopt;
  RolloutSegment out = std::move(lines_[worker].front());
  lines_[worker].pop_front();
  return out;
}

void RolloutQueue::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
    lines_.clear();
  }
  ready_.notify_all();
}

bool RolloutQueue::closed() const {
  std::lock_guard lock(mutex_);
  return closed_;
}

std::size_t RolloutQueue::size() const {
  std::lock_guard lock(mutex_);
  std::size_t n = 0;
  for (const auto& [worker, line] : lines_) n += line.size();
  return n;
}

std::vector<int> appoSchedule(std::int64_t update, int per_update, int workers) {
  std::vector<int> order;
  const std::int64_t first = update * per_update;
  for (int i = 0; i < per_update; ++i) order.push_back(static_cast<int>((first + i) % workers));
  return order;
}

namespace {

constexpr const char* kCsvHeader =
    "step,episode_return,success_rate,collision_rate,timeout_rate,version,policy_loss,"
    "value_loss,entropy,approx_kl,clip_fraction,steps_per_s,eval_return,eval_success";

const TrainingConfig& appoOnly(const TrainingConfig& config) {
  if (config.algorithm != Algorithm::Appo)
    throw InputError(config.source + ": AppoTrainer needs algorithm: appo");
  return detail::validated(config);
}

}  // namespace

/// A policy a worker is to collect its next segment with.
struct PolicyRelease {
  std::int64_t version = 0;
  nn::Mlp actor, critic;
  Eigen::VectorXf log_std;
};

/// What the learner hands out and the workers wait on: per worker, the policy of its next
/// segment, set when the learner has taken its last one.
struct AppoTrainer::Shared {
  RolloutQueue queue;
  std::mutex mutex;
  std::condition_variable released;
  std::vector<std::optional<PolicyRelease>> releases;
  bool stop = false;
  std::exception_ptr error;
};

/// One worker: its environment (held to its task), policy copy and generator.
struct AppoTrainer::Worker {
  int index = 0;
  Environment* env = nullptr;
  core::Rng rng;
  core::Rng episode_seeds;
  nn::Mlp actor, critic;
  Eigen::VectorXf log_std;
  std::int64_t version = -1;
  Eigen::VectorXf obs;
  double episode_return = 0.0;
  std::thread thread;

  void loop(Shared& shared, const PpoConfig& pc);
  RolloutSegment collect(const PpoConfig& pc);
};

RolloutSegment AppoTrainer::Worker::collect(const PpoConfig& pc) {
  const int steps = pc.steps_per_env, act = static_cast<int>(log_std.size());
  RolloutSegment seg;
  seg.worker = index;
  seg.version = version;
  seg.obs.resize(obs.size(), steps);
  seg.actions.resize(act, steps);
  seg.log_prob.resize(steps);
  seg.values.resize(steps);
  Eigen::RowVectorXf rewards(steps), next_values(steps);
  std::vector<std::uint8_t> ended(static_cast<std::size_t>(steps), 0);
  const Eigen::ArrayXf sd = log_std.array().exp();
  Eigen::MatrixXf a(act, 1);
  for (int t = 0; t < steps; ++t) {
    const Eigen::MatrixXf mean = actor.forward(obs);
    for (int i = 0; i < act; ++i) a(i, 0) = mean(i, 0) + sd[i] * float(rng.normal());
    seg.obs.col(t) = obs;
    seg.actions.col(t) = a.col(0);
    seg.log_prob[t] = gaussianLogProb(a, mean, log_std)[0];
    seg.values[t] = critic.forward(obs)(0, 0);
    const StepResult s = env->step(a.col(0).cwiseMax(-1.0f).cwiseMin(1.0f));
    rewards[t] = static_cast<float>(s.reward);
    episode_return += s.reward;
    if (s.terminated || s.truncated) {
      ended[static_cast<std::size_t>(t)] = 1;
      next_values[t] = s.terminated ? 0.0f : critic.forward(s.obs)(0, 0);
      seg.finished.push_back({episode_return, outcomeOf(s)});
      seg.finished_tasks.push_back(env->tasks() > 0 ? index % env->tasks() : -1);
      episode_return = 0.0;
      obs = env->reset(episode_seeds.uniformIndex(kFirstHeldOutSeed));
    } else {
      obs = s.obs;
    }
  }
  const float last = critic.forward(obs)(0, 0);
  for (int t = 0; t < steps; ++t)
    if (!ended[static_cast<std::size_t>(t)])
      next_values[t] = t + 1 < steps ? seg.values[t + 1] : last;
  seg.advantages =
      gaeAdvantages(rewards, seg.values, next_values, ended, 1, pc.gamma, pc.gae_lambda);
  seg.returns = seg.advantages + seg.values;
  return seg;
}

void AppoTrainer::Worker::loop(Shared& shared, const PpoConfig& pc) {
  try {
    for (;;) {
      {  // wait for the policy of the next segment
        std::unique_lock lock(shared.mutex);
        auto& release = shared.releases[static_cast<std::size_t>(index)];
        shared.released.wait(lock, [&] { return shared.stop || release.has_value(); });
        if (shared.stop) return;
        actor.params() = release->actor.params();
        critic.params() = release->critic.params();
        log_std = release->log_std;
        version = release->version;
        release.reset();
      }
      if (!shared.queue.push(collect(pc))) return;
    }
  } catch (...) {
    std::lock_guard lock(shared.mutex);
    if (!shared.error) shared.error = std::current_exception();
    shared.queue.close();
  }
}

AppoTrainer::AppoTrainer(const TrainingConfig& config)
    : AppoTrainer(appoOnly(config), detail::buildEnvironment(config)) {}

// Seed streams: the learner's agent, then the workers' (each worker forks two from it).
AppoTrainer::AppoTrainer(const TrainingConfig& config, EnvironmentHandle env)
    : config_(appoOnly(config)),
      env_(std::move(detail::checkedHandle(env))),
      agent_(env_.train ? env_.train->observationDim() : 0,
             env_.train ? env_.train->actionDim() : 0, config_.ppo,
             core::Rng(config_.trainer.seed).fork()),
      worker_seeds_([&] {
        core::Rng seeds(config_.trainer.seed);
        seeds.fork();
        return core::Rng(seeds.fork());
      }()),
      shared_(std::make_unique<Shared>()),
      window_(config_.trainer.stats_window) {
  if (!env_.train) throw InputError("trainer: the environment handle is incomplete");
  if (config_.trainer.envs > 1 && !env_.make_train)
    throw InputError("trainer.envs = " + std::to_string(config_.trainer.envs) +
                     " needs an environment that can be copied (EnvironmentHandle::make_train)");
  envs_.push_back(std::move(env_.train));
  for (int w = 1; w < config_.trainer.envs; ++w) envs_.push_back(env_.make_train());
  task_outcomes_.resize(static_cast<std::size_t>(std::max(1, envs_.front()->tasks())));
}

AppoTrainer::~AppoTrainer() {
  stopWorkers();
}

void AppoTrainer::release(const std::vector<int>& workers) {
  {
    std::lock_guard lock(shared_->mutex);
    for (int w : workers)
      shared_->releases[static_cast<std::size_t>(w)] =
          PolicyRelease{version_, agent_.actor(), agent_.critic(), agent_.logStd()};
  }
  shared_->released.notify_all();
}

void AppoTrainer::startWorkers() {
  shared_ = std::make_unique<Shared>();
  shared_->releases.resize(envs_.size());
  std::vector<int> all(envs_.size());
  for (std::size_t w = 0; w < all.size(); ++w) all[w] = static_cast<int>(w);
  release(all);
  for (int w = 0; w < static_cast<int>(envs_.size()); ++w) {
    auto worker = std::make_unique<Worker>();
    worker->index = w;
    worker->env = envs_[static_cast<std::size_t>(w)].get();
    worker->rng = core::Rng(worker_seeds_.fork());
    worker->episode_seeds = core::Rng(worker_seeds_.fork());
    worker->actor = agent_.actor();
    worker->critic = agent_.critic();
    if (worker->env->tasks() > 0) worker->env->selectTask(w % worker->env->tasks());
    worker->obs = worker->env->reset(worker->episode_seeds.uniformIndex(kFirstHeldOutSeed));
    workers_.push_back(std::move(worker));
  }
  for (auto& w : workers_)
    w->thread = std::thread([this, raw = w.get()] { raw->loop(*shared_, config_.ppo); });
}

void AppoTrainer::stopWorkers() {
  if (workers_.empty()) return;
  {
    std::lock_guard lock(shared_->mutex);
    shared_->stop = true;
  }
  shared_->queue.close();
  shared_->released.notify_all();
  for (auto& w : workers_)
    if (w->thread.joinable()) w->thread.join();
  workers_.clear();
}

void AppoTrainer::learn(std::vector<RolloutSegment>& segments) {
  const PpoConfig& pc = config_.ppo;
  Eigen::Index n = 0;
  for (const auto& s : segments) n += s.obs.cols();
  PpoBatch all;
  all.obs.resize(agent_.observationDim(), n);
  all.actions.resize(agent_.actionDim(), n);
  all.log_prob.resize(n);
  all.values.resize(n);
  all.advantages.resize(n);
  all.returns.resize(n);
  Eigen::Index at = 0;
  for (const auto& s : segments) {
    const Eigen::Index m = s.obs.cols();
    all.obs.middleCols(at, m) = s.obs;
    all.actions.middleCols(at, m) = s.actions;
    all.log_prob.segment(at, m) = s.log_prob;
    all.values.segment(at, m) = s.values;
    all.advantages.segment(at, m) = s.advantages;
    all.returns.segment(at, m) = s.returns;
    at += m;
  }
  if (pc.anneal_lr)
    agent_.setLearningRate(pc.learning_rate *
                           std::max(0.0, 1.0 - double(step_) / double(config_.trainer.steps)));
  ppoEpochs(agent_, all, pc, log_sums_);
}

std::vector<double> AppoTrainer::taskSuccess() const {
  std::vector<double> out;
  for (const auto& o : task_outcomes_)
    out.push_back(o.empty() ? 0.0 : double(std::count(o.begin(), o.end(), 1)) / double(o.size()));
  return out;
}

void AppoTrainer::iterate(int per_update) {
  const TrainerConfig& tc = config_.trainer;
  const int workers = static_cast<int>(envs_.size());
  const std::vector<int> schedule = appoSchedule(version_, per_update, workers);
  std::vector<RolloutSegment> segments;
  for (int w : schedule) {
    std::optional<RolloutSegment> seg = shared_->queue.take(w);
    if (!seg) break;
    segments.push_back(std::move(*seg));
  }
  {
    std::lock_guard lock(shared_->mutex);
    if (shared_->error) std::rethrow_exception(shared_->error);
  }
  if (segments.size() != schedule.size())
    throw InputError("appo: the rollout queue closed unexpectedly");
  for (const RolloutSegment& seg : segments) {
    step_ += seg.obs.cols();
    for (std::size_t k = 0; k < seg.finished.size(); ++k) {
      window_.push(seg.finished[k]);
      ++episodes_;
      const int task = std::max(0, seg.finished_tasks[k]);
      auto& outcomes = task_outcomes_[static_cast<std::size_t>(task)];
      outcomes.push_back(seg.finished[k].outcome == EpisodeOutcome::Success);
      if (outcomes.size() > std::size_t(tc.stats_window)) outcomes.pop_front();
    }
  }
  learn(segments);
  ++version_;
  release(schedule);
}

TrainerResult AppoTrainer::run(const ProgressCallback& progress) {
  const TrainerConfig& tc = config_.trainer;
  const int per_update =
      config_.appo.min_segments > 0 ? config_.appo.min_segments : static_cast<int>(envs_.size());
  detail::LoopHooks hooks;
  hooks.iterate = [&] { iterate(per_update); };
  hooks.step = [&] { return step_; };
  hooks.evaluate = [&] {
    return evaluate(agent_.actor(), *env_.eval, tc.eval_episodes, tc.eval_seed);
  };
  hooks.status = [&](std::optional<Evaluation> evaluation, double interval_s,
                     std::int64_t interval_steps, double elapsed_s) {
    TrainerStatus s;
    s.step = step_;
    s.total_steps = tc.steps;
    s.episodes = episodes_;
    s.updates = agent_.updates();
    detail::fillTiming(s, interval_s, interval_steps, elapsed_s);
    detail::fillWindow(window_, s);
    detail::fillPpoLosses(log_sums_, s);
    s.evaluation = std::move(evaluation);
    return s;
  };
  hooks.csv_row = [&](const TrainerStatus& s) {
    using detail::csvCell;
    return detail::statusRow(
        s, {std::to_string(version_), csvCell(s.actor_loss), csvCell(s.critic_loss),
            csvCell(s.entropy), csvCell(s.approx_kl), csvCell(s.clip_fraction)});
  };
  hooks.after_report = [&] { log_sums_ = {}; };
  hooks.save_checkpoint = [&](const std::filesystem::path& p) { saveCheckpoint(p); };
  hooks.counts = [&](TrainerResult& r) {
    r.updates = agent_.updates();
    r.episodes = episodes_;
  };
  startWorkers();
  try {
    TrainerResult result = detail::runTrainingLoop(tc, kCsvHeader, hooks, progress);
    stopWorkers();
    return result;
  } catch (...) {
    stopWorkers();
    throw;
  }
}

void AppoTrainer::savePolicy(const std::filesystem::path& path) const {
  learning::savePolicy(path, agent_.actor(), env_.spec_json, trainingConfigJson(config_),
                       env_.waypoints_json);
}

void AppoTrainer::saveCheckpoint(const std::filesystem::path& path) const {
  nn::SafeTensors st;
  detail::addPpoAgent(st, agent_);
  detail::addRng(st, "rng.workers", worker_seeds_);
  detail::addScalar<std::int64_t>(st, "trainer.step", step_);
  detail::addScalar<std::int64_t>(st, "trainer.episodes", episodes_);
  detail::addScalar<std::int64_t>(st, "trainer.version", version_);
  st.setMetadata("format", "pt");
  st.setMetadata("kind", "checkpoint");
  st.setMetadata("algorithm", "appo");
  st.setMetadata("architecture", nn::architectureJson(agent_.actor()));
  st.setMetadata("spec", env_.spec_json);
  st.setMetadata("config", trainingConfigJson(config_));
  st.setMetadata("ppo", ppoConfigJson(config_.ppo));
  st.save(path);
}

void AppoTrainer::resume(const std::filesystem::path& path) {
  const nn::SafeTensors st = nn::SafeTensors::load(path);
  const std::string where = path.string();
  detail::requirePpoCheckpoint(st, where, "appo", "an APPO", env_.spec_json,
                               ppoConfigJson(config_.ppo));
  detail::readPpoAgent(st, agent_);
  detail::readRng(st, "rng.workers", worker_seeds_);
  step_ = detail::readScalar<std::int64_t>(st, "trainer.step");
  episodes_ = detail::readScalar<std::int64_t>(st, "trainer.episodes");
  version_ = detail::readScalar<std::int64_t>(st, "trainer.version");
}

void AppoTrainer::init(const std::filesystem::path& path) {
  const std::string where = path.string();
  if (step_ != 0) throw InputError(where + ": init() must come before training starts");
  const LoadedPolicy policy = loadPolicy(path);
  requireSpec(policy, env_.spec_json);
  detail::requireSameJson(nn::architectureJson(policy.actor), nn::architectureJson(agent_.actor()),
                          where, "mean network (ppo.actor_hidden, ppo.activation)", "architecture",
                          "file", "config");
  agent_.actor().params() = policy.actor.params();
  if (policy.metadata.count("kind") && policy.metadata.at("kind") == "checkpoint" &&
      policy.metadata.count("algorithm") &&
      (policy.metadata.at("algorithm") == "ppo" || policy.metadata.at("algorithm") == "appo")) {
    const nn::SafeTensors st = nn::SafeTensors::load(path);
    nn::readNetwork(st, "critic", agent_.critic());
    const auto act = static_cast<std::int64_t>(agent_.actionDim());
    const std::vector<float> log_std = st.read<float>("log_std", {act});
    agent_.logStd() = Eigen::Map<const Eigen::VectorXf>(log_std.data(), act);
  }
}

}  // namespace hybridnav::learning
