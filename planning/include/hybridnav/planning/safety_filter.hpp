#pragma once

#include <memory>
#include <string>
#include <vector>

#include "hybridnav/planning/local_controller.hpp"
#include "hybridnav/world/robot.hpp"

namespace hybridnav::planning {

/// \brief Settings of SafetyFilter.
/// \brief Steps of one forward check at most; a command whose braking would take longer to
/// check counts as unsafe (so a scene with a_max near 0 or a huge v_max cannot make a rollout
/// endless).
inline constexpr double kMaxRolloutSteps = 4000;

struct SafetyFilterConfig {
  double horizon = 0.2;  ///< the commanded twist is held this long (s), then the robot brakes
                         ///< to a stop at its acceleration limits; the whole motion is checked
  double margin = 0.03;  ///< clearance the footprint keeps from every return (m)
  double step = 0.05;    ///< time step of the forward check (s)
  int v_samples = 6;     ///< fallback speeds, from the commanded one down to 0
  int w_samples = 13;    ///< fallback yaw rates over [-w_max, w_max] (and the commanded one)
  /// Tracked movers (Observation::tracks) are checked along the motion at their predicted
  /// positions, and against the stopped robot until this long from now (s); 0: tracks ignored.
  double track_horizon = 1.0;
  void validate() const;
};

/// \brief A safety filter for any local controller: the commanded arc, held for the horizon
/// and followed by braking to a stop (with the robot's acceleration limits), is rolled forward
/// against the live LiDAR returns of the current scan,
/// for the robot's footprint (circle or rectangle) plus a margin. A safe command passes
/// unchanged; otherwise the nearest safe one of a grid of slower and other-turning commands
/// is sent (nearest in speed first, then yaw rate, each relative to its limit), or a stop.
/// With tracks in the observation, each tracked mover's disc is checked at its predicted
/// position at every step of the motion, then against the stopped robot up to the track
/// horizon, so a person walking into the robot's path vetoes the command too.
/// Dead beams (0) show nothing: without repair a damaged sector is not guarded.
class SafetyFilter final : public LocalController {
 public:
  SafetyFilter(std::unique_ptr<LocalController> inner, world::RobotSpec robot,
               SafetyFilterConfig config = {});
  world::Twist command(const Observation& observation) override;
  void reset() override;
  std::string name() const override { return inner_->name() + "+safety"; }

  /// \brief Whether holding `command` keeps the footprint clear of the observation's returns.
  bool safe(const Observation& observation, const world::Twist& command) const;
  /// \brief Commands replaced since the last reset().
  int interventions() const { return interventions_; }
  LocalController& inner() { return *inner_; }

 private:
  std::vector<world::Vec2> obstacles(const Observation& observation, double reach) const;
  bool clear(const Observation& observation, const world::Twist& command,
             const std::vector<world::Vec2>& points) const;

  std::unique_ptr<LocalController> inner_;
  world::RobotSpec robot_;
  SafetyFilterConfig config_;
  int interventions_ = 0;
};

}  // namespace hybridnav::planning
