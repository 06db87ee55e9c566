#pragma once

#include <memory>
#include <span>
#include <vector>

#include "hybridnav/world/agents.hpp"
#include "hybridnav/world/geometry.hpp"
#include "hybridnav/world/lidar_spec.hpp"
#include "hybridnav/world/occupancy_grid.hpp"
#include "hybridnav/world/shapes.hpp"

namespace hybridnav::world {

namespace detail {
class GridRaycaster;
}

/// \brief A planar range finder simulated by exact raycasting against a grid, static shapes
/// and moving agents (discs).
///
/// Grid rays walk the cells exactly (Amanatides & Woo, "A Fast Voxel Traversal Algorithm for
/// Ray Tracing", Eurographics 1987), so a return is the exact distance to the boundary of the
/// first blocking cell. Empty space is crossed in leaps through a per-quadrant largest-empty-
/// square field computed at construction (4 bytes per cell, about 3 ms for 400 x 400 cells);
/// the leaps land on the same cells the walk would visit, so they change the speed only.
/// Circles, rotated boxes (slab test) and agents are intersected analytically, each only on
/// the beams that its bounding disc subtends.
///
/// Conventions:
/// - Cells outside the grid are free space: a ray that leaves the map reads max_range unless
///   it hits a shape or an agent; a sensor outside the map still sees the map.
/// - A ray that starts inside a blocking cell, a shape or an agent hits at distance 0 and
///   therefore reads min_range.
/// - Cell (i, j) covers [i r, (i + 1) r) x [j r, (j + 1) r) from the origin, as in
///   OccupancyGrid: a ray running exactly along a cell boundary is in the cells above / to
///   the right of it.
///
/// The grid is read once, at construction. Immutable afterwards: `scan` and `castRay` are
/// const, allocate nothing (except the vector-returning overload) and are safe to call from
/// several threads at once.
class Lidar {
 public:
  /// \brief grid: occupied cells block beams; `unknown_blocks` chooses whether unknown cells
  /// do. Throws InputError on a null grid or an invalid spec.
  Lidar(LidarSpec spec, std::shared_ptr<const OccupancyGrid> grid,
        std::vector<Shape> static_shapes = {}, bool unknown_blocks = true);
  const LidarSpec& spec() const { return spec_; }
  const std::shared_ptr<const OccupancyGrid>& grid() const { return grid_; }
  bool unknownBlocks() const { return unknown_blocks_; }

  /// \brief Ranges (m) of one scan from the robot pose (the spec's mount offset applied),
  /// against grid, static shapes and the given agents (discs; one of radius <= 0 is not seen).
  /// out.size() must equal spec().beams; out[k] is beam k at spec().beamAngle(k). Throws
  /// InputError on a wrong out size or a non-finite pose.
  void scan(const Pose2D& robot_pose, std::span<const AgentState> agents,
            std::span<float> out) const;
  /// \brief As above, returning a new vector of spec().beams ranges (m).
  std::vector<float> scan(const Pose2D& robot_pose, std::span<const AgentState> agents = {}) const;
  /// \brief Range (m) of a single ray from a world point (m) at a world angle (rad), clamped to
  /// [min_range, max_range] like a beam. Throws InputError on a non-finite origin or angle.
  double castRay(Vec2 origin, double angle, std::span<const AgentState> agents = {}) const;

 private:
  struct CircleObstacle {
    Vec2 center;
    double radius;
  };
  struct BoxObstacle {
    Vec2 center;
    Vec2 half_extents;
    double cos_yaw;
    double sin_yaw;
    double bounding_radius;
  };
  /// Distance (m) to the first static shape or agent along unit direction (dx, dy) from o,
  /// or `limit` when none is closer.
  double castShapes(Vec2 o, double dx, double dy, double limit,
                    std::span<const AgentState> agents) const;
  /// Calls visit(k) for every beam k that can meet the disc (center, radius) from a sensor at o
  /// heading theta (a superset: the exact test decides).
  template <class Visit>
  void forBeamsNear(Vec2 o, double theta, Vec2 center, double radius, Visit&& visit) const;

  LidarSpec spec_;
  std::shared_ptr<const OccupancyGrid> grid_;
  bool unknown_blocks_ = true;
  std::vector<CircleObstacle> circles_;
  std::vector<BoxObstacle> boxes_;
  std::vector<double> beam_cos_;  ///< cos of each beam angle in the sensor frame
  std::vector<double> beam_sin_;
  std::shared_ptr<const detail::GridRaycaster> raycaster_;
};

}  // namespace hybridnav::world
