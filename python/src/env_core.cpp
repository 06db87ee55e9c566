#include "env_core.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "hybridnav/core/error.hpp"
#include "hybridnav/learning/envs/env_registry.hpp"
#include "hybridnav/learning/training/train_config.hpp"

namespace hybridnav::python {

using core::InputError;

namespace {

constexpr int kMaxVecEnvs = 256;

EnvSource fromTrainingConfig(const learning::TrainingConfig& config) {
  return {config.env_yaml, config.base_dir, config.source};
}

}  // namespace

EnvSource envSourceFromFile(const std::filesystem::path& path) {
  return fromTrainingConfig(learning::loadTrainingConfig(path));
}

EnvSource envSourceFromText(const std::string& text, const std::filesystem::path& base_dir,
                            const std::string& source) {
  return fromTrainingConfig(learning::parseTrainingConfig(text, source, base_dir));
}

learning::NavEnvConfig navConfig(const EnvSource& source, bool eval) {
  try {
    const std::string type = learning::environmentType(source.env_yaml);
    if (type != "navigation")
      throw InputError("env.type: NavEnv needs a navigation environment, got " + core::quote(type));
    learning::NavEnvConfig config = learning::parseNavEnvConfig(source.env_yaml, source.base_dir);
    config.validate();
    return eval ? learning::evaluationConfig(std::move(config)) : config;
  } catch (const InputError& e) {
    throw InputError(source.source + ": " + e.what());
  }
}

std::pair<Eigen::VectorXf, Eigen::VectorXf> observationBounds(const learning::NavSpec& spec) {
  const int dim = spec.observationDim();
  Eigen::VectorXf low = Eigen::VectorXf::Constant(dim, -1.0f);
  Eigen::VectorXf high = Eigen::VectorXf::Constant(dim, 1.0f);
  const int scan = spec.scanChannels() * spec.bins;
  low.head(scan).setZero();
  const int targets = spec.next_waypoint ? 2 : 1;
  for (int t = 0; t < targets; ++t) {  // distance, cos and sin of the bearing
    low[scan + 3 * t] = 0.0f;
    high[scan + 3 * t] = std::numeric_limits<float>::infinity();
  }
  return {low, high};
}

EnvCore::EnvCore(const learning::NavEnvConfig& config, std::uint64_t seed, std::uint64_t stride)
    : env_(std::make_unique<learning::NavEnv>(config)), next_seed_(seed), stride_(stride) {}

const Eigen::VectorXf& EnvCore::reset(std::optional<std::uint64_t> seed) {
  if (seed) next_seed_ = *seed;
  episode_seed_ = next_seed_;
  next_seed_ += stride_;
  obs_ = env_->reset(episode_seed_);
  running_ = true;
  started_ = true;
  return_ = 0.0;
  length_ = 0;
  return obs_;
}

EpisodeStep EnvCore::step(const Eigen::Ref<const Eigen::VectorXf>& action) {
  if (!running_) throw std::logic_error("NavEnv.step: no episode is running; call reset() first");
  EpisodeStep s;
  s.result = env_->step(action);
  return_ += s.result.reward;
  ++length_;
  s.episode_return = return_;
  s.episode_length = length_;
  obs_ = s.result.obs;
  if (s.result.terminated || s.result.truncated) running_ = false;
  return s;
}

VecCore::VecCore(const learning::NavEnvConfig& config, int n, std::uint64_t seed, int threads) {
  // Each environment holds its own scene pool (about 31 MiB for td3_clean.yaml's 24 layouts).
  if (n < 1 || n > kMaxVecEnvs)
    throw InputError("VecNavEnv: n must be in [1, " + std::to_string(kMaxVecEnvs) + "], got " +
                     std::to_string(n));
  if (threads < 1 || threads > 256)
    throw InputError("VecNavEnv: threads must be in [1, 256], got " + std::to_string(threads));
  if (threads > 1) pool_ = std::make_unique<nn::WorkerPool>(std::min(threads, n));
  envs_.resize(static_cast<std::size_t>(n));
  nn::parallelFor(pool_.get(), n, [&](int i) {
    envs_[static_cast<std::size_t>(i)] = std::make_unique<EnvCore>(
        config, seed + static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(n));
  });
  obs_dim_ = envs_.front()->env().observationDim();
  steps_.resize(static_cast<std::size_t>(n));
}

void VecCore::reset(std::optional<std::uint64_t> seed, float* obs) {
  nn::parallelFor(pool_.get(), size(), [&](int i) {
    std::optional<std::uint64_t> s;
    if (seed) s = *seed + static_cast<std::uint64_t>(i);
    const Eigen::VectorXf& o = envs_[static_cast<std::size_t>(i)]->reset(s);
    Eigen::Map<Eigen::VectorXf>(obs + static_cast<std::ptrdiff_t>(i) * obs_dim_, obs_dim_) = o;
  });
}

VecStep VecCore::step(const float* actions, float* obs, std::vector<float>& final_obs) {
  const int n = size();
  for (int i = 0; i < n; ++i)
    if (!envs_[static_cast<std::size_t>(i)]->running())
      throw std::logic_error("VecNavEnv.step: call reset() first");
  VecStep out;
  out.rewards.resize(static_cast<std::size_t>(n));
  out.terminated.resize(static_cast<std::size_t>(n));
  out.truncated.resize(static_cast<std::size_t>(n));
  std::vector<std::uint8_t> ended(static_cast<std::size_t>(n), 0);
  std::vector<std::uint64_t> seeds(static_cast<std::size_t>(n), 0);
  std::vector<Eigen::VectorXf> finals(static_cast<std::size_t>(n));
  nn::parallelFor(pool_.get(), n, [&](int i) {
    const auto k = static_cast<std::size_t>(i);
    EnvCore& env = *envs_[k];
    const Eigen::Map<const Eigen::VectorXf> a(actions + 2 * static_cast<std::ptrdiff_t>(i), 2);
    steps_[k] = env.step(a);
    const learning::StepResult& r = steps_[k].result;
    out.rewards[k] = r.reward;
    out.terminated[k] = r.terminated;
    out.truncated[k] = r.truncated;
    if (r.terminated || r.truncated) {
      ended[k] = 1;
      seeds[k] = env.episodeSeed();
      finals[k] = r.obs;
      env.reset();
    }
    Eigen::Map<Eigen::VectorXf>(obs + static_cast<std::ptrdiff_t>(i) * obs_dim_, obs_dim_) =
        env.obs();
  });
  final_obs.clear();
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!ended[k]) continue;
    out.ended.push_back(i);
    out.final_steps.push_back(steps_[k]);
    out.final_seeds.push_back(seeds[k]);
    final_obs.insert(final_obs.end(), finals[k].data(), finals[k].data() + finals[k].size());
  }
  return out;
}

}  // namespace hybridnav::python
