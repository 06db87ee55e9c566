#pragma once

#include <span>
#include <string>

#include "hybridnav/mapping/tracking.hpp"
#include "hybridnav/world/geometry.hpp"
#include "hybridnav/world/lidar_spec.hpp"
#include "hybridnav/world/robot.hpp"

namespace hybridnav::planning {

/// \brief What a local controller sees at one control step.
///
/// The scan is the sensor's output as the robot gets it (possibly corrupted: 0 = dead
/// beam); it and the tracks are valid for the duration of the command() call only.
struct Observation {
  world::Pose2D pose{};           ///< robot pose (m, rad)
  world::Twist twist{};           ///< current velocity (m/s, rad/s)
  std::span<const float> scan;    ///< ranges (m), beam k at lidar.beamAngle(k)
  world::LidarSpec lidar{};       ///< the sensor the scan came from
  world::Pose2D waypoint{};       ///< the waypoint to track now
  world::Pose2D next_waypoint{};  ///< the one after it (the waypoint itself when it is last)
  world::Pose2D goal{};           ///< the final goal
  bool final_waypoint = false;    ///< the waypoint is the goal
  double dt = 0.1;                ///< control period (s)
  /// \brief Confirmed tracks of obstacles the map lacks (people), at the scan's time, world
  /// frame; empty when nothing tracks them.
  std::span<const mapping::Track> tracks;
};

/// \brief A local controller: observation in, velocity command out.
///
/// The single method a user implements to put their own controller behind a global planner.
/// Configure in the constructor; reset() is called at the start of every run.
class LocalController {
 public:
  virtual ~LocalController() = default;
  virtual world::Twist command(const Observation& observation) = 0;
  virtual void reset() {}
  /// \brief A short name for tables ("pure-pursuit", "dwa", "td3").
  virtual std::string name() const = 0;
};

/// \brief Settings of PurePursuit.
struct PurePursuitConfig {
  double v_max = 0.5;             ///< cruise speed (m/s)
  double w_max = 1.0;             ///< yaw-rate limit (rad/s)
  double rotate_threshold = 1.0;  ///< heading error beyond which it turns in place (rad)
  double slow_radius = 0.6;       ///< slows down linearly inside this distance to the goal (m)
  double stop_distance = 0.0;     ///< stops if a beam within +-30 deg reads below it (m); 0 = off
  void validate() const;
};

/// \brief Pure pursuit (Coulter 1992): drive the arc through the tracked waypoint,
/// curvature 2 sin(alpha) / L with alpha the bearing and L the distance to it.
class PurePursuit final : public LocalController {
 public:
  explicit PurePursuit(PurePursuitConfig config = {});
  world::Twist command(const Observation& observation) override;
  std::string name() const override { return "pure-pursuit"; }

 private:
  PurePursuitConfig config_;
};

/// \brief Settings of Dwa.
struct DwaConfig {
  world::DiffDriveLimits limits{};  ///< velocity and acceleration limits of the robot
  double robot_radius = 0.2;        ///< footprint radius for the clearance test (m)
  double safety_margin = 0.05;      ///< extra clearance a trajectory must keep (m)
  double horizon = 1.5;             ///< simulated time of each candidate (s)
  double sim_dt = 0.1;              ///< step of the candidate rollouts (s)
  int v_samples = 7;                ///< speeds sampled in the dynamic window
  int w_samples = 15;               ///< yaw rates sampled in the dynamic window
  double heading_weight = 0.8;      ///< alpha: alignment with the waypoint at the end
  double clearance_weight = 0.3;    ///< beta: distance to the nearest scan point (capped)
  double velocity_weight = 0.4;     ///< gamma: forward speed
  double progress_weight = 1.0;     ///< distance gained toward the waypoint
  double clearance_cap = 1.0;       ///< clearance beyond this earns nothing more (m)
  int max_points = 120;             ///< scan points kept as obstacles (subsampled)
  double track_margin = 0.1;        ///< extra clearance kept from a track's predicted disc (m)
  double track_horizon = 3.0;  ///< tracks also may not reach a rollout's end pose this soon (s)
  void validate() const;
};

/// \brief The Dynamic Window Approach (Fox, Burgard & Thrun 1997): sample admissible
/// (v, w) within one control period's acceleration of the current twist, roll each out for
/// the horizon against the scan's points, drop those that come within radius + margin, and
/// take the best weighted sum of heading, clearance, speed and progress toward the waypoint.
/// Dead beams (0) are ignored. The BARN challenge's baseline is a DWA planner.
///
/// Velocity-aware with tracks: each rollout step at time tau is also checked against every
/// track's disc moved on to position + tau velocity (dropped within radius + safety_margin +
/// track_margin of it; its clearance counts toward the clearance term), and so is the
/// rollout's end pose, where the robot would wait, from the horizon up to track_horizon. The
/// robot thus yields to a person about to cross its path instead of seeing only where the
/// person stands now, and does not stop on the person's way. When every candidate clear of the
/// scan meets a track, it takes the one that meets it last.
class Dwa final : public LocalController {
 public:
  explicit Dwa(DwaConfig config = {});
  world::Twist command(const Observation& observation) override;
  std::string name() const override { return "dwa"; }

 private:
  DwaConfig config_;
};

}  // namespace hybridnav::planning
