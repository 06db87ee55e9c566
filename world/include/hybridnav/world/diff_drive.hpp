#pragma once

#include "hybridnav/world/geometry.hpp"
#include "hybridnav/world/robot.hpp"

namespace hybridnav::world {

/// \brief Exact unicycle motion over dt under a constant twist:
/// x' = v cos(theta), y' = v sin(theta), theta' = w, integrated in closed form (a circular
/// arc, or a straight line when w = 0).
Pose2D integrateUnicycle(const Pose2D& pose, const Twist& twist, double dt);

/// \brief Differential-drive kinematics with velocity and acceleration limits.
///
/// Each step clamps the command to [v_min, v_max] x [-w_max, w_max], moves the current
/// twist toward it by at most a_max dt and alpha_max dt, then integrates the arc exactly
/// with that twist held for dt.
class DiffDrive {
 public:
  explicit DiffDrive(DiffDriveLimits limits = {});

  /// \brief The twist actually applied when `command` is asked for from `current` (m/s, rad/s).
  Twist limit(const Twist& current, const Twist& command, double dt) const;
  /// \brief Advances pose and twist by dt seconds toward `command`; returns the new pose.
  Pose2D step(Pose2D& pose, Twist& twist, const Twist& command, double dt) const;
  const DiffDriveLimits& limits() const { return limits_; }

 private:
  DiffDriveLimits limits_;
};

}  // namespace hybridnav::world
