#pragma once

#include <memory>
#include <optional>
#include <string>

#include "hybridnav/learning/observation.hpp"
#include "hybridnav/learning/policy.hpp"
#include "hybridnav/planning/local_controller.hpp"
#include "hybridnav/planning/waypoint_handoff.hpp"
#include "hybridnav/world/scene.hpp"

namespace hybridnav::cli {

/// \brief The local controllers the command line offers, by name.
std::string controllerNames();

/// \brief The policy the td3 controllers use when --policy is not given: the clean-trained one
/// of the shipped pair, ahead in every navigation measure (the navigator fills dead beams
/// from its map, so damage reaches it only with --raw-scan).
inline constexpr const char* kShippedPolicy = "data/policies/td3_clean.safetensors";

/// \brief Builds the named controller for each scene (the policy file is read once).
class ControllerFactory {
 public:
  /// \brief Throws UsageError on an unknown name; InputError on a bad policy file.
  ControllerFactory(const std::string& name, const std::string& policy_path);
  /// \brief Throws InputError when a policy's sensor spec does not match the scene's LiDAR.
  std::unique_ptr<planning::LocalController> make(const world::Scene& scene) const;
  /// \brief False for the end-to-end baseline that ignores the global plan.
  bool usesGlobalPlan() const { return name_ != "e2e-td3"; }
  /// \brief Waypoint handoff suited to the controller (a policy tracks goals 1-4 m away).
  planning::WaypointConfig waypoints() const;

 private:
  std::string name_;
  std::optional<learning::LoadedPolicy> policy_;
  learning::NavSpec spec_{};
};

}  // namespace hybridnav::cli
