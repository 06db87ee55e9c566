#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "hybridnav/mapping/tracking.hpp"
#include "hybridnav/planning/global_planner.hpp"
#include "hybridnav/planning/local_controller.hpp"
#include "hybridnav/planning/waypoint_handoff.hpp"
#include "hybridnav/world/scoring.hpp"
#include "hybridnav/world/simulator.hpp"

namespace hybridnav::mapping {
class OccupancyMap;
}

namespace hybridnav::planning {

/// \brief Whether the robot knows the map before it drives.
enum class MapMode {
  Known,    ///< the belief is the scene's grid
  Unknown,  ///< the belief is built online from the LiDAR; unknown space is planned through
};

/// \brief Settings of a Navigator.
struct NavigatorConfig {
  MapMode map_mode = MapMode::Known;
  /// \brief Unknown-map mode only: the belief starts from this map (resampled onto the
  /// scene's window; e.g. one that `explore` saved) instead of all unknown, and the LiDAR
  /// keeps updating it. Null: start from nothing.
  std::shared_ptr<const world::OccupancyGrid> prior_map;
  bool use_global_plan = true;         ///< false: the controller drives straight at the goal
  WaypointConfig waypoints{0.5, 0.4};  ///< handoff spacing and switch radius (m)
  double plan_time_limit = 1.0;        ///< budget of each plan (s, wall clock)
  double clearance_margin = 0.15;      ///< planned paths keep radius + this free (m)
  double replan_deviation = 1.0;       ///< replan when the robot is this far from the path (m)
  double stuck_distance = 0.3;         ///< stuck when it moved less than this ... (m)
  double stuck_time = 6.0;             ///< ... over this much simulated time (s)
  double recovery_backup_time = 1.0;   ///< recovery: back up (or wait) for this long (s)
  double recovery_rotate_time = 1.5;   ///< recovery: then rotate for this long (s)
  double replan_interval = 2.0;        ///< with no valid plan, retry after this long (s)
  int max_replans = 100;               ///< stop replanning after this many (the run goes on)
  int mapping_interval = 3;            ///< unknown map: integrate every this many scans
  int scan_snapshots = 4;              ///< scans kept for pictures (evenly in time)
  /// \brief Damaged beams (reading 0) reach the local controller as the ranges the robot's
  /// map predicts (the known map, or the belief built so far); false passes them as 0.
  bool fill_dead_beams = true;
  /// \brief Perception each control step: the scan's returns are classified against the
  /// robot's map (known or belief), the ones the map lacks clustered and tracked; the
  /// confirmed tracks reach the controller (Observation::tracks), dead beams are filled from
  /// the map and the tracks' predicted discs, and an online belief leaves out the returns of
  /// moving tracks. false: no tracks, dead beams from the map alone.
  bool track_obstacles = true;
  mapping::PerceptionConfig perception{};  ///< settings of the tracking
  void validate() const;
};

/// \brief One scan kept for drawing.
struct ScanSnapshot {
  world::Pose2D pose{};
  std::vector<float> ranges;
};

/// \brief What happened during one navigation run.
struct NavigationResult {
  bool reached_goal = false;
  bool timed_out = false;
  int collisions = 0;  ///< contact events the simulator counted
  int replans = 0;     ///< plans after the first
  int recoveries = 0;  ///< stuck recoveries
  PlanStatus first_plan_status = PlanStatus::NoPath;
  std::vector<world::Pose2D> first_path;  ///< the first global path
  std::vector<world::Pose2D> path;        ///< the last global path
  std::vector<world::Pose2D> waypoints;   ///< the last path's waypoints
  std::vector<world::TimedPose> trajectory;
  std::vector<world::Twist> twists;  ///< applied twist at each trajectory sample
  std::vector<std::vector<world::AgentState>> agent_tracks;  ///< agents at each sample
  std::vector<ScanSnapshot> scans;
  std::optional<world::OccupancyGrid> belief;  ///< the final belief (unknown-map mode)
  double wall_time_s = 0.0;
};

/// \brief How one leg of a NavigationSession ended.
enum class LegOutcome {
  Reached,      ///< the robot came within the scene's goal tolerance of the leg's goal
  Stopped,      ///< the caller's stop condition held
  LegTimedOut,  ///< the leg's own time budget ran out (the episode goes on)
  EpisodeOver,  ///< the simulator's episode ended: its time limit, or a contact in EndEpisode mode
};

/// \brief Name of an outcome ("reached", "stopped", "leg timeout", "episode over").
const char* legOutcomeName(LegOutcome outcome);

/// \brief One simulator episode driven leg by leg: a global strategy hands goals one after
/// another, the belief (unknown-map mode) and the recorded trajectory carry over.
///
/// Each leg plans on the robot's belief (with radius + clearance margin, or the bare radius
/// when that finds no path), hands the path as waypoints to the local controller, and replans
/// when the robot strays from the path, when progress stalls (stuck detection, then a
/// recovery: back up, rotate, replan), or, in unknown-map mode, when newly seen obstacles
/// block the current path. The session sets the simulator's goal to the leg's goal, so the
/// simulator's own goal test and tolerance decide arrival.
class NavigationSession {
 public:
  /// \brief Resets the simulator with `seed` and, in unknown-map mode, starts the belief from
  /// the first scan. The planner, controller and simulator must outlive the session.
  NavigationSession(GlobalPlanner& planner, LocalController& controller, NavigatorConfig config,
                    world::Simulator& sim, std::uint64_t seed);
  ~NavigationSession();
  NavigationSession(const NavigationSession&) = delete;
  NavigationSession& operator=(const NavigationSession&) = delete;

  /// \brief Drives to `goal` until it is reached, `stop()` returns true (checked after every
  /// step), `leg_time_limit` seconds of simulated time pass, or the episode ends.
  LegOutcome driveTo(const world::Pose2D& goal, double leg_time_limit = 1e300,
                     const std::function<bool()>& stop = {});

  /// \brief The simulator's state after the last step.
  const world::StepResult& state() const;
  /// \brief The belief built while driving (unknown-map mode), else nullptr.
  const mapping::OccupancyMap* belief() const;
  /// \brief Whether the episode is over (time limit, or contact in EndEpisode mode).
  bool episodeOver() const;
  /// \brief The run so far (trajectory, paths, counters).
  const NavigationResult& result() const;
  /// \brief Completes the result (final flags, belief grid, wall time) and hands it over.
  NavigationResult finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// \brief The hybrid navigator: a global planner's path handed as waypoints to a local
/// controller, in the simulator, from the scene's start to its goal (one NavigationSession
/// leg). The run ends at the goal, at the scene's time limit, or at the first contact when
/// the simulator ends episodes on contact.
class Navigator {
 public:
  Navigator(GlobalPlanner& planner, LocalController& controller, NavigatorConfig config = {});

  /// \brief One run from the simulator's reset(seed) to its end.
  NavigationResult run(world::Simulator& sim, std::uint64_t seed);

 private:
  GlobalPlanner* planner_;
  LocalController* controller_;
  NavigatorConfig config_;
};

}  // namespace hybridnav::planning
