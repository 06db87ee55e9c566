#pragma once

#include <cstdint>
#include <vector>

#include "hybridnav/learning/algorithms/ppo.hpp"
#include "hybridnav/learning/algorithms/td3.hpp"
#include "hybridnav/learning/limits.hpp"

/// The size budget of a training config's networks and buffers, against the limits of
/// learning/limits.hpp and nn/limits.hpp.
namespace hybridnav::learning {

/// \brief Parameters of a network of `layers` on `input_dim` rows (weights and biases).
std::int64_t networkParameters(int input_dim, const std::vector<nn::Layer>& layers);

/// \brief Throws InputError naming the field when the actor and critics of `config` on these
/// dimensions exceed a limit: layer widths, critics, batch size, parameters,
/// activations per batch, replay memory, update counts.
void requireNetworkBudget(const Td3Config& config, int observation_dim, int action_dim);

/// \brief The same for PPO: widths, parameters, minibatch activations and the memory of one
/// iteration's rollout of `envs` environment copies.
void requirePpoBudget(const PpoConfig& config, int envs, int observation_dim, int action_dim);

}  // namespace hybridnav::learning
