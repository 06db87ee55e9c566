#pragma once

#include <string>

namespace hybridnav::world {

/// \brief The robot's collision footprint, centred on the pose (x forward).
struct Footprint {
  enum class Kind { Circle, Rectangle };
  Kind kind = Kind::Circle;
  double radius = 0.2;  ///< circle radius (m)
  double length = 0.5;  ///< rectangle extent along x (m)
  double width = 0.4;   ///< rectangle extent along y (m)

  /// \brief Radius of the smallest disc about the pose that contains the footprint (m).
  double boundingRadius() const;
  /// \brief Throws InputError naming the field on a non-positive or non-finite size, or a
  /// bounding radius beyond kMaxRobotRadius (limits.hpp).
  void validate() const;
};

/// \brief Velocity and acceleration limits of a differential-drive robot.
struct DiffDriveLimits {
  double v_min = 0.0;      ///< slowest forward speed (m/s); negative allows reversing
  double v_max = 0.5;      ///< fastest forward speed (m/s)
  double w_max = 1.0;      ///< fastest yaw rate magnitude (rad/s)
  double a_max = 1.0;      ///< linear acceleration limit (m/s^2); <= 0 means unlimited
  double alpha_max = 2.0;  ///< angular acceleration limit (rad/s^2); <= 0 means unlimited
  void validate() const;
};

/// \brief Everything the simulator needs to know about the robot body.
struct RobotSpec {
  Footprint footprint{};
  DiffDriveLimits limits{};
  void validate() const {
    footprint.validate();
    limits.validate();
  }
};

}  // namespace hybridnav::world
