#include "hybridnav/mapping/scan_repair.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "hybridnav/core/error.hpp"

namespace hybridnav::mapping {
namespace {

/// Distance along the ray from o at `angle` to the disc (center, radius); 0 from inside it,
/// infinity when the ray misses it.
double rayDisc(world::Vec2 o, double angle, world::Vec2 center, double radius) {
  const world::Vec2 u{std::cos(angle), std::sin(angle)};
  const world::Vec2 oc = center - o;
  const double c = oc.squaredNorm() - radius * radius;
  if (c <= 0.0) return 0.0;
  const double b = u.dot(oc);
  const double disc = b * b - c;
  if (b <= 0.0 || disc < 0.0) return std::numeric_limits<double>::infinity();
  return b - std::sqrt(disc);
}

}  // namespace

double castGridRay(const world::OccupancyGrid& map, world::Vec2 origin, double angle,
                   double max_range) {
  constexpr world::CellState outside = world::CellState::Free;  // as the LiDAR sees it
  const double res = map.resolution();
  const world::Vec2 o = map.origin();
  const double dx = std::cos(angle), dy = std::sin(angle);
  // Position in cell units.
  const double px = (origin.x - o.x) / res, py = (origin.y - o.y) / res;
  int i = static_cast<int>(std::floor(px)), j = static_cast<int>(std::floor(py));
  if (map.at(i, j, outside) == world::CellState::Occupied) return 0.0;
  const int step_i = dx > 0 ? 1 : -1, step_j = dy > 0 ? 1 : -1;
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double delta_i = dx != 0.0 ? std::abs(1.0 / dx) : inf;
  const double delta_j = dy != 0.0 ? std::abs(1.0 / dy) : inf;
  double next_i = dx > 0 ? (i + 1 - px) * delta_i : dx < 0 ? (px - i) * delta_i : inf;
  double next_j = dy > 0 ? (j + 1 - py) * delta_j : dy < 0 ? (py - j) * delta_j : inf;
  const double limit = max_range / res;  // in cell units
  for (;;) {
    double t;
    if (next_i < next_j) {
      t = next_i;
      next_i += delta_i;
      i += step_i;
    } else {
      t = next_j;
      next_j += delta_j;
      j += step_j;
    }
    if (t >= limit) return max_range;
    if (map.at(i, j, outside) == world::CellState::Occupied) return t * res;
  }
}

std::size_t fillDeadBeams(const world::OccupancyGrid& map, const world::Pose2D& robot_pose,
                          const world::LidarSpec& spec, std::span<float> ranges) {
  return fillDeadBeams(map, {}, 0.0, robot_pose, spec, ranges);
}

std::size_t fillDeadBeams(const world::OccupancyGrid& map, std::span<const Track> tracks,
                          double time, const world::Pose2D& robot_pose,
                          const world::LidarSpec& spec, std::span<float> ranges) {
  if (static_cast<int>(ranges.size()) != spec.beams)
    throw core::InputError("fillDeadBeams: " + std::to_string(ranges.size()) + " ranges for a " +
                           std::to_string(spec.beams) + "-beam LiDAR");
  const world::Vec2 origin = robot_pose.transform(spec.mount.position());
  const double heading = robot_pose.theta + spec.mount.theta;
  std::vector<world::Vec2> centers;
  for (const Track& t : tracks) centers.push_back(t.positionAt(time));
  std::size_t filled = 0;
  for (int k = 0; k < spec.beams; ++k) {
    float& r = ranges[static_cast<std::size_t>(k)];
    if (r != 0.0f) continue;
    const double angle = heading + spec.beamAngle(k);
    double d = castGridRay(map, origin, angle, spec.max_range);
    for (std::size_t m = 0; m < tracks.size(); ++m)
      d = std::min(d, rayDisc(origin, angle, centers[m], tracks[m].radius));
    r = static_cast<float>(std::clamp(d, spec.min_range, spec.max_range));
    ++filled;
  }
  return filled;
}

ScanMemory::ScanMemory(const world::OccupancyGrid& extent)
    : grid_(extent.width(), extent.height(), extent.resolution(), extent.origin()) {}

void ScanMemory::clear() {
  for (const world::CellIndex& c : marked_) grid_.set(c, world::CellState::Free);
  marked_.clear();
}

void ScanMemory::insert(const world::Pose2D& robot_pose, const world::LidarSpec& spec,
                        std::span<const float> ranges) {
  const world::Vec2 origin = robot_pose.transform(spec.mount.position());
  const double heading = robot_pose.theta + spec.mount.theta;
  const double nudge = 0.5 * grid_.resolution();
  const int n = std::min(spec.beams, static_cast<int>(ranges.size()));
  for (int k = 0; k < n; ++k) {
    const double r = ranges[static_cast<std::size_t>(k)];
    if (!(r > 0.0) || r >= spec.max_range - 1e-6) continue;
    const double a = heading + spec.beamAngle(k);
    const auto c = grid_.cellAt(origin + (r + nudge) * world::Vec2{std::cos(a), std::sin(a)});
    if (!c || grid_.at(*c) == world::CellState::Occupied) continue;
    grid_.set(*c, world::CellState::Occupied);
    marked_.push_back(*c);
  }
}

}  // namespace hybridnav::mapping
