// The size budget of training configs (training/budget.hpp): checked before anything is allocated.
#include "hybridnav/learning/algorithms/budget.hpp"

#include <algorithm>
#include <string>
#include <type_traits>
#include <variant>

#include "hybridnav/core/error.hpp"

namespace hybridnav::learning {
namespace {

using core::InputError;

struct NetworkSize {
  std::int64_t parameters = 0;
  std::int64_t rows = 0;  ///< summed output rows of every layer: activations per sample
};

NetworkSize networkSize(int input_dim, const std::vector<nn::Layer>& layers) {
  NetworkSize size;
  std::int64_t rows = input_dim;
  for (const nn::Layer& layer : layers) {
    std::visit(
        [&](const auto& l) {
          using T = std::decay_t<decltype(l)>;
          if constexpr (std::is_same_v<T, nn::Linear>) {
            size.parameters += rows * l.out_features + l.out_features;
            rows = l.out_features;
          } else if constexpr (std::is_same_v<T, nn::Conv1d>) {
            const std::int64_t length = (rows - l.passthrough) / std::max(l.in_channels, 1);
            const std::int64_t length_out = (length - l.kernel) / std::max(l.stride, 1) + 1;
            size.parameters +=
                std::int64_t{l.out_channels} * l.in_channels * l.kernel + l.out_channels;
            rows = l.out_channels * length_out + l.passthrough;
          }
        },
        layer);
    size.rows += rows;
  }
  return size;
}

void requireIn(std::int64_t v, std::int64_t lo, std::int64_t hi, const std::string& field) {
  if (v < lo || v > hi)
    throw InputError(field + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                     "] (the limit), got " + std::to_string(v));
}

void requireWidths(const std::vector<int>& widths, const std::string& field) {
  for (std::size_t k = 0; k < widths.size(); ++k)
    requireIn(widths[k], 1, nn::kMaxLayerWidth, field + "[" + std::to_string(k) + "]");
}

void requireEncoder(const nn::ConvEncoder& e) {
  requireIn(e.channels, 1, kMaxObservationDim, "td3.encoder.channels");
  requireIn(e.bins, 1, kMaxObservationDim, "td3.encoder.bins");
  for (std::size_t k = 0; k < e.stages.size(); ++k)
    requireIn(e.stages[k].out_channels, 1, nn::kMaxLayerWidth,
              "td3.encoder.stages[" + std::to_string(k) + "].out_channels");
  requireIn(std::int64_t{e.channels} * e.bins, 1, kMaxObservationDim,
            "td3.encoder channels x bins");
  e.validate();
}

}  // namespace

std::int64_t networkParameters(int input_dim, const std::vector<nn::Layer>& layers) {
  return networkSize(input_dim, layers).parameters;
}

void requireNetworkBudget(const Td3Config& c, int observation_dim, int action_dim) {
  requireIn(observation_dim, 1, kMaxObservationDim, "observation dimension");
  requireIn(action_dim, 1, kMaxActionDim, "action dimension");
  requireWidths(c.actor_hidden, "td3.actor_hidden");
  requireWidths(c.critic_hidden, "td3.critic_hidden");
  requireIn(c.num_critics, 1, kMaxCritics, "td3.num_critics");
  requireIn(c.batch_size, 1, kMaxBatchSize, "td3.batch_size");
  requireIn(c.gradient_steps, 0, kMaxGradientSteps, "td3.gradient_steps");

  // The layer lists of Td3Agent: an optional encoder, then the MLP. An encoder that does not
  // fit the observation is Td3Agent's error to report; the MLP alone is sized here then.
  std::vector<nn::Layer> actor, critic;
  if (c.encoder) requireEncoder(*c.encoder);
  const int extra = c.encoder ? observation_dim - c.encoder->inputRows() : -1;
  if (extra >= 0) {
    actor = nn::convEncoderLayers(*c.encoder, extra);
    critic = nn::convEncoderLayers(*c.encoder, extra + action_dim);
  }
  for (const nn::Layer& l : nn::mlpLayers(c.actor_hidden, action_dim, nn::Relu{}, nn::Tanh{}))
    actor.push_back(l);
  for (const nn::Layer& l : nn::mlpLayers(c.critic_hidden, 1)) critic.push_back(l);
  const NetworkSize a = networkSize(observation_dim, actor);
  const NetworkSize q = networkSize(observation_dim + action_dim, critic);
  const std::int64_t parameters = a.parameters + c.num_critics * q.parameters;
  if (parameters > nn::kMaxNetworkParameters)
    throw InputError("td3: the actor and " + std::to_string(c.num_critics) + " critics have " +
                     std::to_string(parameters) + " parameters, more than the limit of " +
                     std::to_string(nn::kMaxNetworkParameters) +
                     " (narrower actor_hidden / critic_hidden)");
  const std::int64_t rows = std::max(a.rows, q.rows);
  if (rows * c.batch_size > nn::kMaxBatchActivations)
    throw InputError("td3.batch_size " + std::to_string(c.batch_size) + " times " +
                     std::to_string(rows) + " activations per sample exceeds the limit of " +
                     std::to_string(nn::kMaxBatchActivations));

  // Observation and next observation, action and reward as floats, two flag bytes.
  const double row_bytes = 4.0 * (2.0 * observation_dim + action_dim + 1) + 2.0;
  if (static_cast<double>(c.buffer_size) * row_bytes > static_cast<double>(kMaxReplayBytes))
    throw InputError("td3.buffer_size " + std::to_string(c.buffer_size) + " of " +
                     std::to_string(static_cast<std::int64_t>(row_bytes)) +
                     "-byte transitions exceeds the replay limit of " +
                     std::to_string(kMaxReplayBytes >> 30) + " GiB");
}

}  // namespace hybridnav::learning

namespace hybridnav::learning {

void requirePpoBudget(const PpoConfig& c, int envs, int observation_dim, int action_dim) {
  requireIn(observation_dim, 1, kMaxObservationDim, "observation dimension");
  requireIn(action_dim, 1, kMaxActionDim, "action dimension");
  requireWidths(c.actor_hidden, "ppo.actor_hidden");
  requireWidths(c.critic_hidden, "ppo.critic_hidden");
  requireIn(c.minibatch_size, 1, kMaxBatchSize, "ppo.minibatch_size");
  const NetworkSize a = networkSize(observation_dim, nn::mlpLayers(c.actor_hidden, action_dim));
  const NetworkSize v = networkSize(observation_dim, nn::mlpLayers(c.critic_hidden, 1));
  if (a.parameters + v.parameters > nn::kMaxNetworkParameters)
    throw InputError(
        "ppo: the mean and value networks have " + std::to_string(a.parameters + v.parameters) +
        " parameters, more than the limit of " + std::to_string(nn::kMaxNetworkParameters));
  if (std::max(a.rows, v.rows) * c.minibatch_size > nn::kMaxBatchActivations)
    throw InputError("ppo.minibatch_size " + std::to_string(c.minibatch_size) +
                     " exceeds the activation limit of " +
                     std::to_string(nn::kMaxBatchActivations));
  // One iteration's rollout: observation, action and six per-step values as floats.
  const double bytes = 4.0 * (observation_dim + action_dim + 6) * double(envs) * c.steps_per_env;
  if (bytes > static_cast<double>(kMaxReplayBytes))
    throw InputError("ppo.steps_per_env " + std::to_string(c.steps_per_env) + " x trainer.envs " +
                     std::to_string(envs) + " rollouts exceed the memory limit of " +
                     std::to_string(kMaxReplayBytes >> 30) + " GiB");
}

}  // namespace hybridnav::learning
