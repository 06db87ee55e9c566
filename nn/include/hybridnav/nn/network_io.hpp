// Private: networks to and from safetensors (shared by policy files and checkpoints).
#pragma once

#include <string>

#include "hybridnav/nn/network.hpp"
#include "hybridnav/nn/safetensors.hpp"

namespace hybridnav::nn {

/// \brief {"input_dim": n, "layers": [...]} with PyTorch class names.
std::string architectureJson(const Mlp& net);
/// \brief The (zero-initialised) network an architecture JSON describes; InputError prefixed
/// with `context` on malformed or unknown entries.
Mlp networkFromArchitecture(const std::string& json, const std::string& context);

/// \brief Adds the network's parameters as F32 tensors "<prefix>.<layer>.weight|bias".
void addNetwork(SafeTensors& st, const std::string& prefix, const Mlp& net);
/// \brief Reads those tensors into `net` (its architecture fixes the expected shapes); InputError
/// naming the tensor on a missing or misshapen one, or a non-finite value.
void readNetwork(const SafeTensors& st, const std::string& prefix, Mlp& net);
/// \brief Whether tensor `name` belongs to the network under `prefix`.
bool isNetworkTensor(const std::string& name, const std::string& prefix);

}  // namespace hybridnav::nn
