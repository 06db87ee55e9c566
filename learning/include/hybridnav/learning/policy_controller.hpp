#pragma once

#include <string>

#include "hybridnav/learning/envs/observation.hpp"
#include "hybridnav/nn/network.hpp"
#include "hybridnav/planning/local_controller.hpp"

namespace hybridnav::learning {

/// \brief A trained policy's deterministic actor (TD3's actor, or PPO's mean action) behind
/// the planning::LocalController contract.
///
/// Builds the policy's observation (scan bins, the tracked waypoint in polar form, the last
/// action) exactly as NavEnv does in training and maps its tanh output to a twist.
class PolicyController final : public planning::LocalController {
 public:
  /// \brief actor: observation -> 2 actions in [-1, 1]; throws InputError when its input size
  /// differs from the spec's observation size.
  PolicyController(nn::Mlp actor, NavSpec spec, std::string name = "policy");

  world::Twist command(const planning::Observation& observation) override;
  void reset() override;
  std::string name() const override { return name_; }
  const NavSpec& spec() const { return builder_.spec(); }

 private:
  nn::Mlp actor_;
  ObservationBuilder builder_;
  Eigen::Vector2f last_action_ = Eigen::Vector2f::Zero();
  std::string name_;
};

}  // namespace hybridnav::learning
