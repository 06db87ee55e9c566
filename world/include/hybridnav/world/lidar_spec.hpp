#pragma once

#include "hybridnav/world/geometry.hpp"

namespace hybridnav::world {

/// \brief A planar scanning range finder.
///
/// Beam k (0 <= k < beams) points at angle_min() + k * angleIncrement() in the sensor frame
/// (counter-clockwise, 0 = straight ahead). A full circle (fov = 2 pi) has no repeated beam.
/// Ranges are metres: a beam with no return inside max_range reads max_range, a return
/// closer than min_range reads min_range. A reading of exactly 0 only appears through
/// corruption (a damaged beam).
struct LidarSpec {
  int beams = 360;          ///< number of beams
  double fov = 2.0 * kPi;   ///< field of view (rad), (0, 2 pi]
  double min_range = 0.1;   ///< (m)
  double max_range = 10.0;  ///< (m)
  Pose2D mount{};           ///< sensor pose in the robot frame

  /// \brief Angle of the first beam in the sensor frame (rad).
  double angleMin() const { return fov >= 2.0 * kPi - 1e-9 ? -kPi : -0.5 * fov; }
  /// \brief Angular step between beams (rad).
  double angleIncrement() const {
    if (beams <= 1) return 0.0;
    return fov >= 2.0 * kPi - 1e-9 ? fov / beams : fov / (beams - 1);
  }
  /// \brief Angle of beam k in the sensor frame (rad).
  double beamAngle(int k) const { return angleMin() + k * angleIncrement(); }
  /// \brief Throws InputError naming the field on a bad value (beams beyond kMaxLidarBeams
  /// of limits.hpp included).
  void validate() const;
  friend bool operator==(const LidarSpec&, const LidarSpec&) = default;
};

}  // namespace hybridnav::world
