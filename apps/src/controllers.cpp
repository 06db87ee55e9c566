#include "controllers.hpp"

#include "cli.hpp"

namespace hybridnav::cli {

std::string controllerNames() {
  return "pure-pursuit, dwa";
}

ControllerFactory::ControllerFactory(const std::string& name, const std::string& policy_path)
    : name_(name) {
  (void)policy_path;
  if (name_ != "pure-pursuit" && name_ != "dwa")
    throw UsageError("unknown controller '" + name_ + "' (valid controllers: " + controllerNames() +
                     ")");
}

std::unique_ptr<planning::LocalController> ControllerFactory::make(
    const world::Scene& scene) const {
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
