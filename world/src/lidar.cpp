#include "hybridnav/world/lidar.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "hybridnav/world/error.hpp"
#include "lidar_grid.hpp"

namespace hybridnav::world {
namespace {

/// Distance along the unit ray o + t (dx, dy) to the disc (c, radius), 0 when o is inside,
/// or `best` when the disc is missed or not closer.
double rayDisc(Vec2 o, double dx, double dy, Vec2 c, double radius, double best) {
  const double ox = o.x - c.x, oy = o.y - c.y;
  const double cc = ox * ox + oy * oy - radius * radius;
  if (cc <= 0.0) return 0.0;
  const double b = ox * dx + oy * dy;
  if (b >= 0.0) return best;
  const double disc = b * b - cc;
  if (disc < 0.0) return best;
  // The nearer root, written without cancellation: t0 = cc / t1 with t1 = -b + sqrt(disc).
  const double t = cc / (std::sqrt(disc) - b);
  return std::min(t, best);
}

/// One slab of the ray-box test in the box frame; false when the ray misses the slab.
bool slab(double o, double d, double half, double& t_near, double& t_far) {
  if (d == 0.0) return std::abs(o) <= half;
  const double inv = 1.0 / d;
  double t1 = (-half - o) * inv, t2 = (half - o) * inv;
  if (t1 > t2) std::swap(t1, t2);
  t_near = std::max(t_near, t1);
  t_far = std::min(t_far, t2);
  return true;
}

void requirePositiveFinite(double v, const std::string& field) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw InputError("lidar: " + field + " must be positive and finite, got " + std::to_string(v));
}

void requireFiniteCenter(Vec2 c, const std::string& field) {
  if (!std::isfinite(c.x) || !std::isfinite(c.y))
    throw InputError("lidar: " + field + " must be finite");
}

}  // namespace

Lidar::Lidar(LidarSpec spec, std::shared_ptr<const OccupancyGrid> grid,
             std::vector<Shape> static_shapes, bool unknown_blocks)
    : spec_(spec), grid_(std::move(grid)), unknown_blocks_(unknown_blocks) {
  spec_.validate();
  if (!grid_) throw InputError("lidar: grid must not be null");
  for (std::size_t k = 0; k < static_shapes.size(); ++k) {
    const std::string field = "static_shapes[" + std::to_string(k) + "]";
    if (const auto* c = std::get_if<Circle>(&static_shapes[k])) {
      requireFiniteCenter(c->center, field + ".center");
      requirePositiveFinite(c->radius, field + ".radius");
      circles_.push_back({c->center, c->radius});
    } else {
      const Box& b = std::get<Box>(static_shapes[k]);
      requireFiniteCenter(b.center, field + ".center");
      requirePositiveFinite(b.half_extents.x, field + ".half_extents.x");
      requirePositiveFinite(b.half_extents.y, field + ".half_extents.y");
      if (!std::isfinite(b.yaw)) throw InputError("lidar: " + field + ".yaw must be finite");
      boxes_.push_back(
          {b.center, b.half_extents, std::cos(b.yaw), std::sin(b.yaw), b.half_extents.norm()});
    }
  }
  beam_cos_.resize(static_cast<std::size_t>(spec_.beams));
  beam_sin_.resize(static_cast<std::size_t>(spec_.beams));
  for (int k = 0; k < spec_.beams; ++k) {
    const double a = spec_.beamAngle(k);
    beam_cos_[static_cast<std::size_t>(k)] = std::cos(a);
    beam_sin_[static_cast<std::size_t>(k)] = std::sin(a);
  }
  raycaster_ = std::make_shared<const detail::GridRaycaster>(*grid_, unknown_blocks_);
}

double Lidar::castShapes(Vec2 o, double dx, double dy, double limit,
                         std::span<const AgentState> agents) const {
  double best = limit;
  for (const CircleObstacle& c : circles_) best = rayDisc(o, dx, dy, c.center, c.radius, best);
  for (const AgentState& a : agents) best = rayDisc(o, dx, dy, a.position, a.radius, best);
  for (const BoxObstacle& b : boxes_) {
    const double rx = o.x - b.center.x, ry = o.y - b.center.y;
    const double ox = b.cos_yaw * rx + b.sin_yaw * ry, oy = -b.sin_yaw * rx + b.cos_yaw * ry;
    const double bx = b.cos_yaw * dx + b.sin_yaw * dy, by = -b.sin_yaw * dx + b.cos_yaw * dy;
    double t_near = -1e300, t_far = 1e300;
    if (!slab(ox, bx, b.half_extents.x, t_near, t_far)) continue;
    if (!slab(oy, by, b.half_extents.y, t_near, t_far)) continue;
    if (t_near > t_far || t_far < 0.0) continue;
    best = std::min(best, std::max(t_near, 0.0));
  }
  return best;
}

void Lidar::scan(const Pose2D& robot_pose, std::span<const AgentState> agents,
                 std::span<float> out) const {
  if (out.size() != static_cast<std::size_t>(spec_.beams))
    throw InputError("lidar: scan output has " + std::to_string(out.size()) +
                     " ranges, lidar.beams is " + std::to_string(spec_.beams));
  if (!isFinite(robot_pose)) throw InputError("lidar: robot pose must be finite");
  const Vec2 o = robot_pose.transform(spec_.mount.position());
  const double theta = robot_pose.theta + spec_.mount.theta;
  const double c = std::cos(theta), s = std::sin(theta);
  for (std::size_t k = 0; k < out.size(); ++k) {
    const double dx = c * beam_cos_[k] - s * beam_sin_[k];
    const double dy = s * beam_cos_[k] + c * beam_sin_[k];
    double r = castShapes(o, dx, dy, spec_.max_range, agents);
    r = raycaster_->cast(o, dx, dy, r);
    out[k] = static_cast<float>(std::max(r, spec_.min_range));
  }
}

std::vector<float> Lidar::scan(const Pose2D& robot_pose, std::span<const AgentState> agents) const {
  std::vector<float> out(static_cast<std::size_t>(spec_.beams));
  scan(robot_pose, agents, out);
  return out;
}

double Lidar::castRay(Vec2 origin, double angle, std::span<const AgentState> agents) const {
  if (!std::isfinite(origin.x) || !std::isfinite(origin.y) || !std::isfinite(angle))
    throw InputError("lidar: ray origin and angle must be finite");
  const double dx = std::cos(angle), dy = std::sin(angle);
  double r = castShapes(origin, dx, dy, spec_.max_range, agents);
  r = raycaster_->cast(origin, dx, dy, r);
  return std::max(r, spec_.min_range);
}

}  // namespace hybridnav::world
