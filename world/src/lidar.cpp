#include "hybridnav/world/lidar.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "hybridnav/core/error.hpp"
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

/// Distance along the unit ray o + t (dx, dy) to the box (centre c, half extents h, yaw with
/// cosine cy and sine sy), 0 when o is inside, or `best` when missed or not closer. Slab test
/// in the box frame.
double rayBox(Vec2 o, double dx, double dy, Vec2 c, Vec2 h, double cy, double sy, double best) {
  const double rx = o.x - c.x, ry = o.y - c.y;
  const double ox = cy * rx + sy * ry, oy = -sy * rx + cy * ry;
  const double bx = cy * dx + sy * dy, by = -sy * dx + cy * dy;
  double t_near = -1e300, t_far = 1e300;
  if (!slab(ox, bx, h.x, t_near, t_far) || !slab(oy, by, h.y, t_near, t_far)) return best;
  if (t_near > t_far || t_far < 0.0) return best;
  return std::min(best, std::max(t_near, 0.0));
}

void requirePositiveFinite(double v, const std::string& field) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw core::InputError("lidar: " + field + " must be positive and finite, got " +
                           std::to_string(v));
}

void requireFiniteCenter(Vec2 c, const std::string& field) {
  if (!std::isfinite(c.x) || !std::isfinite(c.y))
    throw core::InputError("lidar: " + field + " must be finite");
}

constexpr double kCullMargin = 1e-9;  // rad added to a shape's half angle when culling beams

}  // namespace

Lidar::Lidar(LidarSpec spec, std::shared_ptr<const OccupancyGrid> grid,
             std::vector<Shape> static_shapes, bool unknown_blocks)
    : spec_(spec), grid_(std::move(grid)), unknown_blocks_(unknown_blocks) {
  spec_.validate();
  if (!grid_) throw core::InputError("lidar: grid must not be null");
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
      if (!std::isfinite(b.yaw)) throw core::InputError("lidar: " + field + ".yaw must be finite");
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
  for (const AgentState& a : agents)
    if (a.radius > 0.0) best = rayDisc(o, dx, dy, a.position, a.radius, best);
  for (const BoxObstacle& b : boxes_)
    best = rayBox(o, dx, dy, b.center, b.half_extents, b.cos_yaw, b.sin_yaw, best);
  return best;
}

template <class Visit>
void Lidar::forBeamsNear(Vec2 o, double theta, Vec2 center, double radius, Visit&& visit) const {
  const Vec2 v = center - o;
  const double dist = v.norm();
  if (!(dist - radius < spec_.max_range)) return;
  const int n = spec_.beams;
  if (dist <= radius || n == 1) {
    for (int k = 0; k < n; ++k) visit(static_cast<std::size_t>(k));
    return;
  }
  // Beams within the half angle that the bounding disc subtends, counted from beam 0.
  const double half = std::asin(radius / dist) + kCullMargin;
  const double inc = spec_.angleIncrement();
  const double phi = wrapAngle(std::atan2(v.y, v.x) - theta - spec_.angleMin());
  for (const double shifted : {phi, phi + 2.0 * kPi}) {
    const int k0 = std::max(0, static_cast<int>(std::ceil((shifted - half) / inc)));
    const int k1 = static_cast<int>(std::min<double>(n - 1, std::floor((shifted + half) / inc)));
    for (int k = k0; k <= k1; ++k) visit(static_cast<std::size_t>(k));
  }
}

void Lidar::scan(const Pose2D& robot_pose, std::span<const AgentState> agents,
                 std::span<float> out) const {
  if (out.size() != static_cast<std::size_t>(spec_.beams))
    throw core::InputError("lidar: scan output has " + std::to_string(out.size()) +
                           " ranges, lidar.beams is " + std::to_string(spec_.beams));
  if (!isFinite(robot_pose)) throw core::InputError("lidar: robot pose must be finite");
  const Vec2 o = robot_pose.transform(spec_.mount.position());
  const double theta = robot_pose.theta + spec_.mount.theta;
  const double c = std::cos(theta), s = std::sin(theta);
  const auto direction = [&](std::size_t k) {
    return Vec2{c * beam_cos_[k] - s * beam_sin_[k], s * beam_cos_[k] + c * beam_sin_[k]};
  };
  // Shapes and agents first, each only on the beams that can meet it; `out` holds the nearest
  // hit so far, which then bounds the grid walk.
  std::fill(out.begin(), out.end(), static_cast<float>(spec_.max_range));
  const auto disc = [&](Vec2 center, double radius) {
    forBeamsNear(o, theta, center, radius, [&](std::size_t k) {
      const Vec2 d = direction(k);
      out[k] = static_cast<float>(rayDisc(o, d.x, d.y, center, radius, out[k]));
    });
  };
  for (const CircleObstacle& ob : circles_) disc(ob.center, ob.radius);
  for (const AgentState& a : agents)
    if (a.radius > 0.0) disc(a.position, a.radius);
  for (const BoxObstacle& b : boxes_) {
    forBeamsNear(o, theta, b.center, b.bounding_radius, [&](std::size_t k) {
      const Vec2 d = direction(k);
      out[k] = static_cast<float>(
          rayBox(o, d.x, d.y, b.center, b.half_extents, b.cos_yaw, b.sin_yaw, out[k]));
    });
  }
  const detail::GridRaycaster::Origin start = raycaster_->locate(o);
  for (std::size_t k = 0; k < out.size(); ++k) {
    const Vec2 d = direction(k);
    const double r = raycaster_->cast(start, d.x, d.y, out[k]);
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
    throw core::InputError("lidar: ray origin and angle must be finite");
  const double dx = std::cos(angle), dy = std::sin(angle);
  double r = castShapes(origin, dx, dy, spec_.max_range, agents);
  r = raycaster_->cast(origin, dx, dy, r);
  return std::max(r, spec_.min_range);
}

}  // namespace hybridnav::world
