#include "hybridnav/learning/policy_controller.hpp"

#include <string>

#include "hybridnav/core/error.hpp"

namespace hybridnav::learning {

PolicyController::PolicyController(nn::Mlp actor, NavSpec spec, std::string name)
    : actor_(std::move(actor)), builder_(spec), name_(std::move(name)) {
  if (actor_.inputDim() != spec.observationDim() || actor_.outputDim() != spec.actionDim())
    throw core::InputError("policy network takes " + std::to_string(actor_.inputDim()) +
                           " inputs and gives " + std::to_string(actor_.outputDim()) +
                           " outputs, but its observation spec needs " +
                           std::to_string(spec.observationDim()) + " and 2");
}

void PolicyController::reset() {
  builder_.reset();
  last_action_.setZero();
}

world::Twist PolicyController::command(const planning::Observation& o) {
  const Eigen::VectorXf obs =
      builder_.build(o.scan, o.pose, o.waypoint, o.next_waypoint, last_action_);
  const auto& y = actor_.forward(obs);
  last_action_ = y.col(0).head<2>().cwiseMax(-1.0f).cwiseMin(1.0f);
  return builder_.spec().toTwist(last_action_[0], last_action_[1]);
}

}  // namespace hybridnav::learning
