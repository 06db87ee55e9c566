#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "hybridnav/world/geometry.hpp"

namespace hybridnav::world {

class OccupancyGrid;

/// \brief How a moving agent moves.
enum class AgentKind {
  ConstantVelocity,  ///< straight line at constant velocity, bouncing off walls and obstacles
  Patrol,            ///< back and forth along waypoints at constant speed (loops)
  Pedestrian,        ///< walks between random free goals, avoiding others (social force)
};

/// \brief Description of one moving agent (a person, a cart): a disc.
struct AgentSpec {
  AgentKind kind = AgentKind::ConstantVelocity;
  double radius = 0.25;         ///< disc radius (m)
  Vec2 position{};              ///< initial position (m)
  Vec2 velocity{};              ///< ConstantVelocity: initial velocity (m/s)
  std::vector<Vec2> waypoints;  ///< Patrol: the route (m), looped; Pedestrian: fixed goals (m)
  double speed = 1.0;           ///< Patrol / Pedestrian: (preferred) speed (m/s)
};

/// \brief Where an agent is at one instant.
struct AgentState {
  Vec2 position{};
  Vec2 velocity{};
  double radius = 0.25;
};

}  // namespace hybridnav::world
