// The PPO agent's part of a training checkpoint, shared by the PPO and asynchronous PPO
// trainers: networks, log-std, the three optimisers, the update count and the agent's rng.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hybridnav/learning/algorithms/ppo.hpp"
#include "hybridnav/nn/network_io.hpp"
#include "training/checkpoint_io.hpp"

namespace hybridnav::learning::detail {

inline void addPpoAgent(nn::SafeTensors& st, const PpoAgent& agent) {
  nn::addNetwork(st, "actor", agent.actor());
  nn::addNetwork(st, "critic", agent.critic());
  st.add<float>("log_std", {agent.logStd().size()},
                std::span<const float>(agent.logStd().data(),
                                       static_cast<std::size_t>(agent.logStd().size())));
  addAdam(st, "adam.actor", agent.actorOptimizer());
  addAdam(st, "adam.log_std", agent.logStdOptimizer());
  addAdam(st, "adam.critic", agent.criticOptimizer());
  addScalar<std::int64_t>(st, "agent.updates", agent.updates());
  addRng(st, "rng.agent", agent.rng());
}

inline void readPpoAgent(const nn::SafeTensors& st, PpoAgent& agent) {
  nn::readNetwork(st, "actor", agent.actor());
  nn::readNetwork(st, "critic", agent.critic());
  const auto act = static_cast<std::int64_t>(agent.actionDim());
  const std::vector<float> log_std = st.read<float>("log_std", {act});
  agent.logStd() = Eigen::Map<const Eigen::VectorXf>(log_std.data(), act);
  readAdam(st, "adam.actor", agent.actorOptimizer());
  readAdam(st, "adam.log_std", agent.logStdOptimizer());
  readAdam(st, "adam.critic", agent.criticOptimizer());
  agent.setUpdates(readScalar<std::int64_t>(st, "agent.updates"));
  readRng(st, "rng.agent", agent.rng());
}

/// Refuses a checkpoint that is not one of `algorithm` ("ppo" or "appo", called `label` in the
/// message) for this environment and ppo: block.
inline void requirePpoCheckpoint(const nn::SafeTensors& st, const std::string& where,
                                 const std::string& algorithm, const std::string& label,
                                 const std::string& spec_json, const std::string& ppo_json) {
  if (st.metadataValue("kind") != "checkpoint" || st.metadataValue("algorithm") != algorithm)
    throw core::InputError(where + ": not " + label + " training checkpoint");
  requireSameJson(st.requireMetadata("spec"), spec_json, where, "environment", "spec", "checkpoint",
                  "environment");
  requireSameJson(st.requireMetadata("ppo"), ppo_json, where, "ppo configuration", "ppo",
                  "checkpoint", "config");
}

}  // namespace hybridnav::learning::detail
