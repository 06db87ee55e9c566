#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "hybridnav/learning/envs/environment.hpp"
#include "hybridnav/learning/envs/nav_env.hpp"

namespace hybridnav::learning {

/// \brief A training environment and a held-out evaluation copy of it.
struct EnvironmentHandle {
  std::unique_ptr<Environment> train;
  std::unique_ptr<Environment> eval;  ///< same kind, evaluated on held-out seeds
  /// \brief Observation/action spec as a JSON object (stored in policy files' metadata and
  /// checked when a policy is loaded for another scene).
  std::string spec_json;
  /// \brief Builds another training environment equal to `train` as it was constructed (for
  /// parallel rollouts); empty when the handle was assembled by hand.
  std::function<std::unique_ptr<Environment>()> make_train;
  /// \brief {"spacing", "switch_radius"} of the waypoint handoff training tracks (navigation
  /// on global-path waypoints), stored in policy files; empty otherwise.
  std::string waypoints_json;
};

/// \brief Builds the environment that the `env:` block of a training config describes.
///
/// `env_yaml` is that block as YAML text; `type` selects the environment: `pendulum`
/// (Pendulum-v1) or `navigation` (NavEnv: scene generators, goal samplers, rewards,
/// corruption, curriculum). Relative paths resolve against `base_dir`. Throws InputError
/// naming the field on bad input.
EnvironmentHandle makeEnvironment(const std::string& env_yaml,
                                  const std::filesystem::path& base_dir);

/// \brief The `type:` of an `env:` block ("pendulum", "navigation"; "" when it has none).
/// InputError on malformed YAML.
std::string environmentType(const std::string& env_yaml);

/// \brief The held-out evaluation settings of a NavEnv training config, as makeEnvironment's
/// `eval` environment uses them: other generated layouts (another scene seed), the last
/// curriculum stage held, local goals only.
NavEnvConfig evaluationConfig(NavEnvConfig config);

/// \brief Observation and action sizes of the environment of an `env:` block.
struct EnvironmentDims {
  int observation = 0;
  int action = 0;
};

/// \brief The sizes makeEnvironment's environment will have, from the block's type and its
/// observation settings alone (no scene is loaded): what the networks are sized by. Throws
/// InputError on an unknown type or an out-of-range observation setting.
EnvironmentDims environmentDims(const std::string& env_yaml);

/// \brief The env: block with its sensor damage replaced: every episode damaged with `spec`,
/// or never when `spec` is empty or "none" (to evaluate one policy clean and damaged).
std::string withCorruption(const std::string& env_yaml, const std::string& spec);

/// \brief The env: block with env.corruption.fill set to `fill`: none, memory (dead beams filled
/// from a ScanMemory of the episode's earlier scans) or predictor (from the SectorPredictor file
/// `predictor`). InputError on another value.
std::string withDeadBeamFill(const std::string& env_yaml, const std::string& fill,
                             const std::string& predictor = "");

/// \brief YAML mapping `over` merged into `base` (both YAML text): mappings key by key,
/// anything else replaced; InputError naming `where` on malformed YAML. This is how a config
/// changes a field or two of a shared env: block, and how evaluations vary one (hard starts,
/// unseen obstacles).
std::string mergeYaml(const std::string& base, const std::string& over, const std::string& where);

}  // namespace hybridnav::learning
