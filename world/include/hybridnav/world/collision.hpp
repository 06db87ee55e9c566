#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "hybridnav/world/agents.hpp"
#include "hybridnav/world/geometry.hpp"
#include "hybridnav/world/occupancy_grid.hpp"
#include "hybridnav/world/robot.hpp"
#include "hybridnav/world/shapes.hpp"

namespace hybridnav::world {

/// \brief How a CollisionWorld decides each footprint-obstacle pair the broadphase proposes.
enum class Narrowphase {
  Planar,  ///< exact closed-form 2D distances (separating axes, discs): fast and exact
  FclGjk,  ///< fcl::collide and fcl::distance (GJK / MPR in libccd, 1e-9 m distance tolerance)
};

/// \brief What blocks the robot in a CollisionWorld, and how swept checks stop.
struct CollisionConfig {
  bool unknown_is_occupied = true;  ///< unknown cells block like occupied ones
  bool outside_is_occupied = true;  ///< everything outside the grid's rectangle blocks
  double wall_height = 1.0;         ///< z extent given to every FCL object (m); 2D results
                                    ///< do not depend on it
  double sweep_tolerance = 1e-4;    ///< a sweep reports contact once the clearance falls to
                                    ///< this (m)
  Narrowphase narrowphase = Narrowphase::Planar;  ///< pair test behind the FCL broadphase

  /// \brief Throws InputError naming the field on a non-positive or non-finite value.
  void validate() const;
};

/// \brief A block of grid cells: columns [i, i + width), rows [j, j + height).
struct CellBlock {
  int i = 0;
  int j = 0;
  int width = 1;
  int height = 1;
  friend bool operator==(const CellBlock&, const CellBlock&) = default;
};

/// \brief Covers the occupied cells (and the unknown ones if asked) exactly, without overlap,
/// by few axis-aligned blocks. Greedy in row-major order: from each blocked cell not yet
/// covered, the larger of two maximal blocks (grown along the row then upward, or up the
/// column then rightward) over blocked, uncovered cells.
std::vector<CellBlock> mergeBlockedCells(const OccupancyGrid& grid, bool unknown_is_occupied);

/// \brief Collision checks of the robot footprint against the true world, on FCL.
///
/// Static obstacles are the blocked cells, merged by mergeBlockedCells() into fcl::Box
/// objects, and the shapes (Circle -> fcl::Cylinder, Box -> fcl::Box with yaw), all in one
/// FCL dynamic AABB tree broadphase. With `outside_is_occupied`, everything outside the grid's
/// rectangle blocks too (as four half-planes, handled analytically). Agents are discs at the
/// positions given to each query, handled analytically. Everything lives in the plane: every
/// FCL object spans the same z range [0, wall_height].
///
/// Signed distances. Between the footprint and one obstacle the signed distance is the
/// Euclidean distance when they are apart and minus the penetration depth (the length of the
/// shortest translation that separates the two) when they overlap. The broadphase proposes the
/// candidate obstacles (AABB overlap for collisions, AABB-distance pruning for clearance); the
/// narrowphase decides each pair. Narrowphase::Planar computes both signs exactly in closed
/// form; Narrowphase::FclGjk asks fcl::collide / fcl::distance for the collision test and the
/// positive distance (exact to ~1e-9 m) but still computes penetration depths in 2D, because
/// FCL's 3D signed distance on these thin prisms is unreliable (with libccd) or fails (with
/// the independent GJK solver) and may report the depth along z.
///
/// Collision is overlap: exact tangency is not a collision. With FclGjk, overlaps shallower
/// than about 1e-6 m may go unreported (libccd's MPR tolerance on cylinders).
class CollisionWorld {
 public:
  /// \brief Builds the broadphase. Throws InputError on an empty grid, a bad footprint, a bad
  /// config or a shape with a non-positive or non-finite size (naming `shapes[k]`).
  CollisionWorld(const OccupancyGrid& grid, std::vector<Shape> shapes, Footprint footprint,
                 CollisionConfig config = {});
  ~CollisionWorld();
  /// A moved-from CollisionWorld may only be destroyed or assigned to.
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;

  /// \brief True when the footprint at `pose` overlaps a blocked cell, a shape, the outside of
  /// the grid (if configured) or one of `agents`. Throws InputError on a non-finite pose.
  bool collides(const Pose2D& pose, std::span<const AgentState> agents = {}) const;

  /// \brief Signed clearance of the footprint at `pose` (m): the smallest signed distance to
  /// any single obstacle (blocked-cell block, shape, grid border half-plane, agent).
  ///
  /// Positive: the distance to the nearest obstacle. Negative: minus the deepest penetration
  /// into any one overlapping obstacle. That is a lower bound on the translation that frees
  /// the footprint from everything (exact when one obstacle overlaps; a wall split across
  /// several cell blocks counts as several obstacles). +infinity when there is no obstacle.
  /// Throws InputError on a non-finite pose.
  double clearance(const Pose2D& pose, std::span<const AgentState> agents = {}) const;

  /// \brief First contact along the straight motion a -> b, as a fraction in [0, 1].
  ///
  /// The pose moves linearly in x, y and along the shortest arc in theta. Agents start at the
  /// given states and move at their constant velocities for `duration` seconds (the time the
  /// motion takes; 0 holds them still). Conservative advancement (Mirtich 1996): from the
  /// current fraction, step by clearance / B, where B = |b - a| + r_bound |dtheta| + (fastest
  /// agent speed) * duration bounds how far any footprint point moves relative to any obstacle
  /// per unit fraction (r_bound = 0 for a circle, the half diagonal for a rectangle), so no
  /// step can pass through an obstacle, however thin. Returns the first fraction where the
  /// clearance is at most `sweep_tolerance` (the footprint overlaps nothing before it; 0 when
  /// `a` is already in collision), nullopt when the whole motion stays farther than that from
  /// everything. Throws InputError on non-finite input or a negative duration.
  std::optional<double> sweep(const Pose2D& a, const Pose2D& b,
                              std::span<const AgentState> agents = {}, double duration = 0.0) const;

  /// \brief As sweep(), along the exact unicycle arc from `start` under `twist` held for `dt`
  /// seconds (integrateUnicycle); agents move for dt. The fraction is of dt.
  std::optional<double> sweepArc(const Pose2D& start, const Twist& twist, double dt,
                                 std::span<const AgentState> agents = {}) const;

  /// \brief Number of FCL objects in the broadphase: merged cell blocks plus shapes.
  std::size_t obstacleCount() const;
  const Footprint& footprint() const;
  const CollisionConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hybridnav::world
