#pragma once

#include <cstddef>
#include <span>

#include "hybridnav/world/geometry.hpp"
#include "hybridnav/world/lidar_spec.hpp"
#include "hybridnav/world/occupancy_grid.hpp"

namespace hybridnav::mapping {

/// \brief Replaces damaged beams (reading exactly 0) by the ranges the map predicts.
///
/// Each dead beam is cast through `map` from the sensor pose (robot pose with the spec's
/// mount) with an exact cell walk (Amanatides & Woo 1987): the range is the distance to the
/// first occupied cell, or to the edge of the map, clamped to [min_range, max_range]; unknown
/// cells let the beam through. Live beams are left alone. Returns how many beams were filled.
/// This is how the hybrid lets its map stand in for a broken sensor sector: with the known
/// map, or the belief built so far while driving.
std::size_t fillDeadBeams(const world::OccupancyGrid& map, const world::Pose2D& robot_pose,
                          const world::LidarSpec& spec, std::span<float> ranges);

/// \brief The range along one ray through the map (m), as fillDeadBeams casts it.
double castGridRay(const world::OccupancyGrid& map, world::Vec2 origin, double angle,
                   double max_range);

}  // namespace hybridnav::mapping
