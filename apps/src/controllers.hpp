#pragma once

#include <memory>
#include <string>

#include "hybridnav/planning/local_controller.hpp"
#include "hybridnav/world/scene.hpp"

namespace hybridnav::cli {

/// \brief The local controllers the command line offers, by name.
std::string controllerNames();

/// \brief Builds the named controller for each scene (the policy file is read once).
class ControllerFactory {
 public:
  ControllerFactory(const std::string& name, const std::string& policy_path);
  std::unique_ptr<planning::LocalController> make(const world::Scene& scene) const;
  /// \brief False for the end-to-end baseline that ignores the global plan.
  bool usesGlobalPlan() const { return name_ != "e2e-td3"; }

 private:
  std::string name_;
};

}  // namespace hybridnav::cli
