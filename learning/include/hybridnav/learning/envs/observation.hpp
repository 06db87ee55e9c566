#pragma once

#include <Eigen/Core>
#include <deque>
#include <span>
#include <string>

#include "hybridnav/world/geometry.hpp"
#include "hybridnav/world/lidar_spec.hpp"

namespace hybridnav::learning {

/// \brief How dead (zero) LiDAR beams enter the observation.
enum class DamagedBeams {
  Zero,  ///< passed through: a bin with a dead beam reads 0 (the imperfect-sensor setting)
  Mask,  ///< ignored in the bin minimum, plus a validity channel (fraction of live beams)
};

/// \brief Layout of a navigation policy's input and output. Stored in policy files and
/// checked when a policy is used with another sensor.
///
/// Observation = [scan block | goal block | next-waypoint block | last action], the scan
/// block being `frames` stacked frames (oldest first) of `bins` values each (x2 with the
/// validity channel), every value the minimum range in its bin, capped at range_scale and
/// divided by it, in [0, 1] (close obstacles matter most, so the scale is short).
/// Goal block: distance to the current waypoint / goal_scale, cos and sin of its bearing.
struct NavSpec {
  int bins = 20;   ///< scan bins over the field of view
  int frames = 1;  ///< stacked scan frames K
  DamagedBeams damaged = DamagedBeams::Zero;
  bool next_waypoint = false;           ///< include the waypoint after the current one
  bool last_action = true;              ///< include the previous action (2 values in [-1, 1])
  double range_scale = 4.0;             ///< bins read min(range, range_scale) / range_scale (m)
  double goal_scale = 5.0;              ///< distance normalisation (m)
  int lidar_beams = 360;                ///< the sensor the policy was trained with
  double lidar_fov = 2.0 * world::kPi;  ///< (rad)
  double lidar_max_range = 10.0;        ///< (m)
  double v_max = 0.5;                   ///< action 0 maps to v in [0, v_max] (or +-v_max) (m/s)
  double w_max = 1.0;                   ///< action 1 maps to w in [-w_max, w_max] (rad/s)
  bool reverse = false;                 ///< whether v may be negative
  double dt = 0.1;                      ///< control period (s)

  int scanChannels() const { return frames * (damaged == DamagedBeams::Mask ? 2 : 1); }
  int observationDim() const;
  int actionDim() const { return 2; }
  void validate() const;
  /// \brief The twist for a policy action in [-1, 1]^2.
  world::Twist toTwist(float a0, float a1) const;
  std::string toJson() const;
  /// \brief Parses toJson() output; throws InputError naming a missing or bad field.
  static NavSpec fromJson(const std::string& json);
  /// \brief Throws InputError naming the first field in which a policy's spec and the sensor
  /// it is used with differ (beams, field of view, range).
  void requireSensor(const world::LidarSpec& lidar) const;
};

/// \brief Turns scans, poses and waypoints into policy observations, keeping the frame stack.
class ObservationBuilder {
 public:
  explicit ObservationBuilder(NavSpec spec = {});
  /// \brief Clears the frame stack (the next build() fills it with its scan).
  void reset();
  /// \brief The observation for one step. `scan` has spec.lidar_beams ranges (m).
  Eigen::VectorXf build(std::span<const float> scan, const world::Pose2D& pose,
                        const world::Pose2D& waypoint, const world::Pose2D& next_waypoint,
                        const Eigen::Vector2f& last_action);
  /// \brief The scan bins of one frame (bins values, x2 with validity), in [0, 1].
  Eigen::VectorXf bins(std::span<const float> scan) const;
  const NavSpec& spec() const { return spec_; }

 private:
  NavSpec spec_;
  std::deque<Eigen::VectorXf> frames_;
};

}  // namespace hybridnav::learning
