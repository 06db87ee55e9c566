#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "hybridnav/core/random.hpp"
#include "hybridnav/world/agents.hpp"
#include "hybridnav/world/geometry.hpp"
#include "hybridnav/world/occupancy_grid.hpp"
#include "hybridnav/world/shapes.hpp"

namespace hybridnav::world {

/// \brief Parameters of the moving agents; pedestrian dynamics follow the social force model.
struct AgentSystemConfig {
  double max_substep = 0.05;     ///< longest integration step (s)
  double relaxation_time = 0.5;  ///< tau: time to regain the preferred velocity (s)
  double agent_strength = 5.0;   ///< A: repulsion from another agent at contact (m/s^2)
  double agent_range = 0.3;      ///< B: decay length of the agent repulsion (m)
  double agent_cutoff = 3.0;     ///< agents farther than this gap are ignored (m)
  double field_of_view = 200.0 * kPi / 180.0;  ///< 2 phi: angle in which others count fully (rad)
  double behind_weight = 0.5;     ///< c: weight of the repulsion from agents out of view
  double passing_bias = 0.3;      ///< share of the repulsion from an agent ahead turned to the
                                  ///< walker's right, so that head-on walkers pass each other
  double wall_strength = 10.0;    ///< repulsion from the nearest obstacle at contact (m/s^2)
  double wall_range = 0.2;        ///< decay length of the obstacle repulsion (m)
  double wall_cutoff = 1.0;       ///< obstacles farther than this gap are ignored (m)
  double max_speed_factor = 1.3;  ///< speed cap as a multiple of the preferred speed
  double goal_tolerance = 0.3;    ///< a goal is reached within this distance (m)
  double route_clearance = 0.05;  ///< clearance beyond the radius of cells a route crosses (m)
  double goal_clearance = 0.3;    ///< clearance beyond the radius of a random goal (m)
  double lookahead = 0.5;         ///< a route corner this close counts as passed (m)
  double goal_timeout = 60.0;     ///< a goal not reached after this long is given up (s)

  /// \brief Throws InputError naming the field on a non-positive or non-finite value.
  void validate() const;
};

/// \brief The moving agents of a scene, advanced in time over the static world.
///
/// Agents are discs that never overlap an obstacle: a cell that is not free (occupied or
/// unknown), the outside of the grid, or a static shape. An agent whose start overlaps one
/// starts instead at the nearest clear spot (within 3 m; InputError when there is none).
/// - ConstantVelocity: a straight line at constant speed; on contact with an obstacle the
///   velocity component along the contact normal is reflected.
/// - Patrol: starts at `position`, walks to waypoints[0], waypoints[1], ..., the last one,
///   then back to waypoints[0] and round again at `speed`; the position is a closed-form
///   function of time. The route must be clear of obstacles for the disc (checked when the
///   system is built).
/// - Pedestrian: walks at preferred speed `speed` toward a goal, choosing the next goal on
///   arrival. Goals are its waypoints in order (looped) when it has some, otherwise cells drawn
///   at random among the free cells with clearance radius + goal_clearance that are reachable
///   from its start. It heads for the next corner of an A* route over cells with clearance
///   radius + route_clearance (replanned when that corner drops out of sight) and moves by the
///   social force model (Helbing & Molnar, "Social force model for pedestrian dynamics",
///   Phys. Rev. E 51, 1995): relaxation (v0 e - v) / tau toward that corner, repulsion
///   A exp((r_ij - d_ij) / B) from other agents in the circular form of Helbing, Farkas &
///   Vicsek (Nature 407, 2000), weighted by c outside the field of view, and repulsion from
///   the nearest obstacle, plus a push to the right from agents ahead (passing_bias) that
///   breaks the symmetry of head-on encounters; the speed is capped at max_speed_factor * v0.
///   Other agents and the discs passed to step() are also hard for a pedestrian: it never
///   moves into one (nor deeper into one that moved into it). A blocked move slides along the
///   obstacle or stops. ConstantVelocity and Patrol agents ignore other agents.
///
/// Each step is split into substeps of at most max_substep; pedestrian forces use the states
/// at the start of a substep, and agents move in index order.
///
/// Everything random comes from the seed given to reset(), so the same seed gives the same
/// motion.
class AgentSystem {
 public:
  /// \brief Throws InputError on a null grid, a bad config or agent, or a blocked patrol route.
  AgentSystem(std::vector<AgentSpec> agents, std::shared_ptr<const OccupancyGrid> grid,
              std::vector<Shape> static_shapes = {}, AgentSystemConfig config = {});

  /// \brief Back to the initial states at time 0; pedestrians draw new goals from the seed.
  void reset(std::uint64_t seed);
  /// \brief Advances time by dt (s). Pedestrians also keep away from `obstacles` (e.g. the
  /// robot), which are not moved. Throws InputError on a negative or non-finite dt.
  void step(double dt, std::span<const AgentState> obstacles = {});

  const std::vector<AgentState>& states() const { return states_; }
  /// \brief Simulated time since reset (s).
  double time() const { return time_; }
  /// \brief The current goal of agent i (pedestrians only) (m).
  std::optional<Vec2> goal(std::size_t i) const;
  /// \brief How many goals agent i has reached since reset (pedestrians only).
  int arrivals(std::size_t i) const;
  const std::vector<AgentSpec>& specs() const { return specs_; }
  const AgentSystemConfig& config() const { return config_; }

 private:
  struct Terrain;  // precomputed clearance and reachable regions, shared and immutable

  /// Route-following state of one pedestrian.
  struct Walker {
    core::Rng rng{0};
    std::optional<Vec2> goal;
    std::vector<Vec2> route;  ///< corners of the route to the goal, the goal last
    std::size_t next = 0;     ///< index of the route point being followed
    std::size_t waypoint = 0;
    double goal_since = 0.0;  ///< time the goal was chosen (s)
    double planned_at = 0.0;  ///< time the route was planned (s)
    int arrivals = 0;
  };

  void chooseGoal(std::size_t i, bool advance_waypoint);
  void planRoute(std::size_t i);
  Vec2 desiredDirection(std::size_t i);
  Vec2 socialForce(std::size_t i, const std::vector<AgentState>& before,
                   std::span<const AgentState> obstacles, Vec2 e) const;

  std::vector<AgentSpec> specs_;
  std::shared_ptr<const OccupancyGrid> grid_;
  std::vector<Shape> shapes_;
  AgentSystemConfig config_;
  std::shared_ptr<const Terrain> terrain_;
  std::vector<AgentState> initial_;  ///< start states, moved off any obstacle they overlap
  std::vector<AgentState> states_;
  std::vector<Walker> walkers_;
  double time_ = 0.0;
};

}  // namespace hybridnav::world
