#include "controllers.hpp"

#include "cli.hpp"
#include "hybridnav/learning/td3_controller.hpp"
#include "hybridnav/world/error.hpp"

namespace hybridnav::cli {

std::string controllerNames() {
  return "td3, pure-pursuit, dwa, e2e-td3";
}

ControllerFactory::ControllerFactory(const std::string& name, const std::string& policy_path)
    : name_(name) {
  if (name_ == "td3" || name_ == "e2e-td3") {
    policy_ = learning::loadPolicy(policy_path.empty() ? kShippedPolicy : policy_path);
    spec_ = learning::NavSpec::fromJson(policy_->spec_json);
  } else if (name_ != "pure-pursuit" && name_ != "dwa") {
    throw UsageError("unknown controller " + world::quote(name_) +
                     " (valid controllers: " + controllerNames() + ")");
  }
}

planning::WaypointConfig ControllerFactory::waypoints() const {
  if (policy_) return {1.5, 0.6};
  return {0.5, 0.4};
}

std::unique_ptr<planning::LocalController> ControllerFactory::make(
    const world::Scene& scene) const {
  if (policy_) {
    spec_.requireSensor(scene.lidar);
    return std::make_unique<learning::Td3Controller>(policy_->actor, spec_, name_);
  }
  if (name_ == "dwa") {
    planning::DwaConfig c;
    c.limits = scene.robot.limits;
    c.robot_radius = scene.robot.footprint.boundingRadius();
    return std::make_unique<planning::Dwa>(c);
  }
  planning::PurePursuitConfig c;
  c.v_max = scene.robot.limits.v_max;
  c.w_max = scene.robot.limits.w_max;
  return std::make_unique<planning::PurePursuit>(c);
}

}  // namespace hybridnav::cli
