#pragma once

#include <cstdint>

/// Upper bounds on the size of a network, checked before anything is allocated; a value beyond
/// one is an InputError naming the field and the limit. The training limits (learning/limits.hpp)
/// build on these.
namespace hybridnav::nn {

/// \brief Width of one hidden layer (and the hidden state of a recurrent cell).
inline constexpr int kMaxLayerWidth = 16'384;
/// \brief Parameters of the actor and all critics together (2^26: 256 MB of floats; training
/// keeps about five copies: parameters, targets, gradients and two Adam moments).
inline constexpr std::int64_t kMaxNetworkParameters = std::int64_t{1} << 26;
/// \brief Batch size times the summed layer outputs of one network (2^27 floats: 512 MB).
inline constexpr std::int64_t kMaxBatchActivations = std::int64_t{1} << 27;
/// \brief Rows of a network's input and of any layer's output (a Conv1d stage's channels
/// times its length).
inline constexpr int kMaxRows = 1 << 20;

}  // namespace hybridnav::nn
