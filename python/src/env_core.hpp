// The C++ side of the Python environments: NavEnv episodes with Gymnasium's seeding rule, and
// n of them stepped together with auto-reset (no Python types, so it runs without the GIL).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hybridnav/learning/envs/nav_env.hpp"
#include "hybridnav/nn/worker_pool.hpp"

namespace hybridnav::python {

/// \brief An `env:` block with where it came from.
struct EnvSource {
  std::string env_yaml;
  std::filesystem::path base_dir = ".";
  std::string source;  ///< names it in messages (the config file, or "config dict")
};

/// \brief The env: block of a training config file (loadTrainingConfig's checks and messages).
EnvSource envSourceFromFile(const std::filesystem::path& path);
/// \brief From YAML (or JSON) text: a whole training config when it has an `env` key, else the
/// env: block itself; relative paths resolve against base_dir.
EnvSource envSourceFromText(const std::string& text, const std::filesystem::path& base_dir,
                            const std::string& source);

/// \brief The NavEnv settings of a navigation env: block, or its held-out evaluation copy
/// (`eval`, as `hybridnav eval` builds it); InputError prefixed with the source otherwise.
learning::NavEnvConfig navConfig(const EnvSource& source, bool eval);

/// \brief Lower and upper bounds of each observation entry of a spec: scan bins and validity
/// in [0, 1], goal distances in [0, inf), bearings' cos and sin and the last action in [-1, 1].
std::pair<Eigen::VectorXf, Eigen::VectorXf> observationBounds(const learning::NavSpec& spec);

/// \brief What one step of an episode gave, with the episode's totals.
struct EpisodeStep {
  learning::StepResult result;
  double episode_return = 0.0;  ///< over the episode so far
  int episode_length = 0;       ///< steps so far
};

/// \brief One NavEnv with Gymnasium's seeding: reset(seed) runs NavEnv::reset(seed) and sets
/// the stream, reset() takes the stream's next seed. Episode k after reset(seed = s) uses seed
/// s + k stride (stride 1 for a single environment, n for environment i of n started at s + i).
class EnvCore {
 public:
  EnvCore(const learning::NavEnvConfig& config, std::uint64_t seed, std::uint64_t stride);

  /// \brief Starts an episode with `seed` (which also restarts the stream) or the next seed.
  const Eigen::VectorXf& reset(std::optional<std::uint64_t> seed = std::nullopt);
  /// \brief One step; std::logic_error before reset() or after the episode ended.
  EpisodeStep step(const Eigen::Ref<const Eigen::VectorXf>& action);

  learning::NavEnv& env() { return *env_; }
  const learning::NavEnv& env() const { return *env_; }
  const Eigen::VectorXf& obs() const { return obs_; }
  std::uint64_t episodeSeed() const { return episode_seed_; }
  bool running() const { return running_; }
  /// \brief Whether reset() ran at least once.
  bool started() const { return started_; }
  /// \brief The environment was driven outside this class (an evaluation): reset() is due.
  void invalidate() { running_ = false; }

 private:
  std::unique_ptr<learning::NavEnv> env_;
  std::uint64_t next_seed_;
  std::uint64_t stride_;
  std::uint64_t episode_seed_ = 0;
  Eigen::VectorXf obs_;
  bool running_ = false;
  bool started_ = false;
  double return_ = 0.0;
  int length_ = 0;
};

/// \brief What happened in each environment of a vectorised step (arrays of n).
struct VecStep {
  std::vector<double> rewards;
  std::vector<std::uint8_t> terminated, truncated;
  /// \brief Environments whose episode ended this step, with their last step (the observation
  /// there is the final one; obs() already holds the next episode's first).
  std::vector<int> ended;
  std::vector<EpisodeStep> final_steps;  ///< parallel to `ended`
  std::vector<std::uint64_t> final_seeds;
};

/// \brief n NavEnvs stepped together, on `threads` threads (1: the caller's alone), each
/// resetting itself when its episode ends (Gymnasium's vector auto-reset). Environment i
/// starts from seed + i and takes seeds seed + i + k n after.
class VecCore {
 public:
  VecCore(const learning::NavEnvConfig& config, int n, std::uint64_t seed, int threads);

  int size() const { return static_cast<int>(envs_.size()); }
  int observationDim() const { return obs_dim_; }
  /// \brief Resets every environment (seed: the streams restart at seed + i) and writes the
  /// observations, row-major (n, obs_dim), into `obs`.
  void reset(std::optional<std::uint64_t> seed, float* obs);
  /// \brief Steps environment i with row i of `actions` (n, 2), writing the observations
  /// (n, obs_dim) and the final observations (ended.size(), obs_dim) of the ended episodes.
  VecStep step(const float* actions, float* obs, std::vector<float>& final_obs);
  EnvCore& env(int i) { return *envs_[static_cast<std::size_t>(i)]; }

 private:
  std::vector<std::unique_ptr<EnvCore>> envs_;
  std::unique_ptr<nn::WorkerPool> pool_;
  int obs_dim_ = 0;
  std::vector<EpisodeStep> steps_;  // per environment, for the ended ones
};

}  // namespace hybridnav::python
