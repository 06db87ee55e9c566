#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hybridnav/world/agents.hpp"
#include "hybridnav/world/geometry.hpp"
#include "hybridnav/world/lidar_spec.hpp"
#include "hybridnav/world/occupancy_grid.hpp"
#include "hybridnav/world/robot.hpp"
#include "hybridnav/world/shapes.hpp"
#include "hybridnav/world/unseen_obstacles.hpp"

namespace hybridnav::world {

/// \brief The true world of one navigation task: map, static shapes, moving agents, robot,
/// sensor, start and goal.
///
/// The grid is shared and immutable: planner, simulator and scorer read the same map.
struct Scene {
  std::string name;
  std::shared_ptr<const OccupancyGrid> grid;
  std::vector<Shape> shapes;      ///< static obstacles on top of the grid
  std::vector<AgentSpec> agents;  ///< moving agents
  RobotSpec robot{};
  LidarSpec lidar{};
  Pose2D start{};
  Pose2D goal{};
  double goal_tolerance = 0.3;  ///< success radius around the goal (m)
  double time_limit = 100.0;    ///< episode limit (s of simulated time)
  /// \brief A known reference (optimal) path length for scoring, e.g. BARN's L (m).
  std::optional<double> reference_length;
  /// \brief Obstacles the map does not hold, drawn per run onto the route into the true world
  /// (placeUnseenObstacles); the navigation runs add them to `shapes` with the run's seed.
  std::optional<UnseenObstaclesConfig> unseen_obstacles;

  /// \brief Throws InputError if the grid is missing or any field is out of range (limits.hpp
  /// bounds the time limit and the agents).
  void validate() const;
};

}  // namespace hybridnav::world
