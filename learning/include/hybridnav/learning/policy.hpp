#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "hybridnav/learning/algorithms/td3.hpp"
#include "hybridnav/nn/network.hpp"

namespace hybridnav::learning {

/// \brief A trained actor read from a policy file (or from the actor of a checkpoint).
struct LoadedPolicy {
  /// \brief The waypoint handoff the policy was trained with, from the file's metadata
  /// (nullopt for policies trained on local goals only).
  std::optional<std::pair<double, double>> waypoints() const;
  /// \brief The algorithm that trained it: "td3", "ppo" or "appo" from the training config in
  /// the metadata; "" when the file does not say.
  std::string algorithm() const;

  nn::Mlp actor;                                ///< observation -> action in [-1, 1]^n
  std::string spec_json;                        ///< observation/action spec it was trained with
  std::string config_json;                      ///< the training config (JSON)
  std::map<std::string, std::string> metadata;  ///< the file's whole __metadata__
  std::string source;                           ///< the file it came from
};

/// \brief Writes a policy file atomically: safetensors with the actor's tensors named as the
/// state_dict of a PyTorch nn.Sequential under the prefix "actor." ("actor.0.weight",
/// "actor.0.bias", "actor.2.weight", ... with the layer index of Linear / Conv1d in the layer
/// list), float32, row-major (Linear weight [out, in], Conv1d weight [out, in, kernel]).
///
/// __metadata__ holds "format": "pt", "kind": "policy", "architecture" (JSON: input_dim and the
/// layer list with PyTorch class names, e.g. {"type":"Linear","out_features":400},
/// {"type":"ReLU"}, {"type":"Tanh"}; Conv1d with in_channels, out_channels, kernel_size, stride,
/// passthrough rows and its fused activation), "spec" (`spec_json`, a JSON object) and "config"
/// (`config_json`, JSON; empty means {}) and, when given, "waypoints" (`waypoints_json`: the
/// {"spacing", "switch_radius"} of the waypoint handoff it was trained to track, so that
/// deployment uses the same rule). Throws InputError on malformed JSON or an unwritable path.
void savePolicy(const std::filesystem::path& path, const nn::Mlp& actor,
                const std::string& spec_json, const std::string& config_json,
                const std::string& waypoints_json = "");
/// \brief savePolicy of the agent's actor.
void savePolicy(const std::filesystem::path& path, const Td3Agent& agent,
                const std::string& spec_json, const std::string& config_json);

/// \brief Reads a policy file, or the actor of a training checkpoint.
///
/// Rebuilds the network from the recorded architecture and requires every tensor it needs with
/// exactly that shape, dtype F32 and finite values; a missing, misshapen or (in a policy file)
/// unexpected tensor is an InputError naming the file and the tensor, as is any other problem
/// with the file.
LoadedPolicy loadPolicy(const std::filesystem::path& path);

/// \brief Refuses a policy trained for another observation/action spec: compares the policy's
/// spec with `expected_spec_json` field by field and throws InputError naming the file and the
/// first differing field with both values.
void requireSpec(const LoadedPolicy& policy, const std::string& expected_spec_json);

}  // namespace hybridnav::learning
