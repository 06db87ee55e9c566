#pragma once

#include <variant>
#include <vector>

#include "hybridnav/world/geometry.hpp"

namespace hybridnav::world {

/// \brief A static disc obstacle (a column, a BARN cylinder), metres.
struct Circle {
  Vec2 center{};
  double radius = 0.0;
  friend bool operator==(const Circle&, const Circle&) = default;
};

/// \brief A static rectangular obstacle: centre, half extents along its own axes, yaw (rad).
struct Box {
  Vec2 center{};
  Vec2 half_extents{};
  double yaw = 0.0;
  friend bool operator==(const Box&, const Box&) = default;
};

/// \brief A static obstacle placed on top of the occupancy grid.
using Shape = std::variant<Circle, Box>;

}  // namespace hybridnav::world
