#include "hybridnav/world/collision.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "hybridnav/core/error.hpp"
#include "hybridnav/world/diff_drive.hpp"

namespace hybridnav::world {
namespace {

using S = double;
constexpr double kInf = std::numeric_limits<double>::infinity();
/// GJK stopping threshold for FCL distances (m): keeps clearances exact to ~1e-9 m.
constexpr double kGjkTolerance = 1e-9;

// ---------------------------------------------------------------------------------------------
// Exact planar signed distances (negative = minus the penetration depth).

struct PlacedFootprint {
  Pose2D pose;
  bool circle = true;
  double radius = 0.0;
  Vec2 half{};

  Box asBox() const { return Box{pose.position(), half, pose.theta}; }
  /// Half extents of the axis-aligned bounding box (m).
  Vec2 aabbHalf() const {
    if (circle) return {radius, radius};
    const double c = std::abs(std::cos(pose.theta)), s = std::abs(std::sin(pose.theta));
    return {half.x * c + half.y * s, half.x * s + half.y * c};
  }
};

PlacedFootprint place(const Footprint& fp, const Pose2D& pose) {
  PlacedFootprint f;
  f.pose = pose;
  f.circle = fp.kind == Footprint::Kind::Circle;
  f.radius = fp.radius;
  f.half = {0.5 * fp.length, 0.5 * fp.width};
  return f;
}

double signedDistancePointBox(Vec2 p, const Box& b) {
  const double c = std::cos(b.yaw), s = std::sin(b.yaw);
  const Vec2 d = p - b.center;
  const double qx = std::abs(c * d.x + s * d.y) - b.half_extents.x;
  const double qy = std::abs(-s * d.x + c * d.y) - b.half_extents.y;
  if (qx > 0.0 || qy > 0.0) return std::hypot(std::max(qx, 0.0), std::max(qy, 0.0));
  return std::max(qx, qy);
}

std::array<Vec2, 4> corners(const Box& b) {
  const Pose2D frame{b.center.x, b.center.y, b.yaw};
  const double hx = b.half_extents.x, hy = b.half_extents.y;
  return {frame.transform({hx, hy}), frame.transform({-hx, hy}), frame.transform({-hx, -hy}),
          frame.transform({hx, -hy})};
}

/// Separating axes: when the boxes overlap, the shortest separating translation lies along
/// one of the four edge normals; when apart, the closest pair involves a corner of one box.
double signedDistanceBoxBox(const Box& a, const Box& b) {
  const Vec2 ua{std::cos(a.yaw), std::sin(a.yaw)}, va{-ua.y, ua.x};
  const Vec2 ub{std::cos(b.yaw), std::sin(b.yaw)}, vb{-ub.y, ub.x};
  const Vec2 d = b.center - a.center;
  double gap = -kInf;
  for (const Vec2 n : {ua, va, ub, vb}) {
    const double ra =
        a.half_extents.x * std::abs(ua.dot(n)) + a.half_extents.y * std::abs(va.dot(n));
    const double rb =
        b.half_extents.x * std::abs(ub.dot(n)) + b.half_extents.y * std::abs(vb.dot(n));
    gap = std::max(gap, std::abs(d.dot(n)) - ra - rb);
  }
  if (gap < 0.0) return gap;
  double best = kInf;
  for (const Vec2 p : corners(a)) best = std::min(best, signedDistancePointBox(p, b));
  for (const Vec2 p : corners(b)) best = std::min(best, signedDistancePointBox(p, a));
  return best;
}

double signedDistanceToDisc(const PlacedFootprint& f, Vec2 center, double radius) {
  if (f.circle) return distance(f.pose.position(), center) - f.radius - radius;
  return signedDistancePointBox(center, f.asBox()) - radius;
}

double signedDistanceToShape(const PlacedFootprint& f, const Shape& shape) {
  if (const auto* c = std::get_if<Circle>(&shape))
    return signedDistanceToDisc(f, c->center, c->radius);
  const Box& b = std::get<Box>(shape);
  if (f.circle) return signedDistancePointBox(f.pose.position(), b) - f.radius;
  return signedDistanceBoxBox(f.asBox(), b);
}

/// Smallest signed distance to the four half-planes outside [lo, hi].
double signedDistanceToOutside(const PlacedFootprint& f, Vec2 lo, Vec2 hi) {
  const Vec2 e = f.aabbHalf();
  const Vec2 p = f.pose.position();
  return std::min({p.x - e.x - lo.x, hi.x - p.x - e.x, p.y - e.y - lo.y, hi.y - p.y - e.y});
}

double signedDistanceToAgents(const PlacedFootprint& f, std::span<const AgentState> agents) {
  double best = kInf;
  for (const AgentState& a : agents)
    best = std::min(best, signedDistanceToDisc(f, a.position, a.radius));
  return best;
}

// ---------------------------------------------------------------------------------------------
// FCL plumbing.

fcl::Transform3<S> planarTransform(double x, double y, double yaw, double height) {
  fcl::Transform3<S> tf = fcl::Transform3<S>::Identity();
  const double c = std::cos(yaw), s = std::sin(yaw);
  fcl::Matrix3<S> r;
  r << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  tf.linear() = r;
  tf.translation() = fcl::Vector3<S>(x, y, 0.5 * height);
  return tf;
}

/// An FCL object in the plane whose world AABB is the exact box of its planar extent. FCL's
/// own bound for any rotated object is a cube of its 3D half diagonal (z included), which
/// would inflate the broadphase candidates of every yawed footprint and Box.
class PlanarObject : public fcl::CollisionObject<S> {
 public:
  PlanarObject(std::shared_ptr<fcl::CollisionGeometry<S>> geometry, const Pose2D& pose,
               Vec2 aabb_half, double height)
      : fcl::CollisionObject<S>(std::move(geometry),
                                planarTransform(pose.x, pose.y, pose.theta, height)) {
    aabb.min_ = fcl::Vector3<S>(pose.x - aabb_half.x, pose.y - aabb_half.y, 0.0);
    aabb.max_ = fcl::Vector3<S>(pose.x + aabb_half.x, pose.y + aabb_half.y, height);
  }
};

Vec2 aabbHalf(const Shape& shape) {
  if (const auto* c = std::get_if<Circle>(&shape)) return {c->radius, c->radius};
  const Box& b = std::get<Box>(shape);
  const double c = std::abs(std::cos(b.yaw)), s = std::abs(std::sin(b.yaw));
  return {b.half_extents.x * c + b.half_extents.y * s, b.half_extents.x * s + b.half_extents.y * c};
}

std::shared_ptr<fcl::CollisionGeometry<S>> fclGeometry(const Shape& shape, double height) {
  if (const auto* c = std::get_if<Circle>(&shape))
    return std::make_shared<fcl::Cylinder<S>>(c->radius, height);
  const Box& b = std::get<Box>(shape);
  return std::make_shared<fcl::Box<S>>(2.0 * b.half_extents.x, 2.0 * b.half_extents.y, height);
}

/// The obstacle side of a broadphase pair (the query footprint carries no user data).
const Shape& obstacleOf(fcl::CollisionObject<S>* o1, fcl::CollisionObject<S>* o2) {
  void* data = o1->getUserData() != nullptr ? o1->getUserData() : o2->getUserData();
  return *static_cast<const Shape*>(data);
}

struct AnyCollision {
  const PlacedFootprint* footprint = nullptr;
  bool planar = true;
  fcl::CollisionRequest<S> request{};
  bool hit = false;
};

bool anyCollisionCallback(fcl::CollisionObject<S>* o1, fcl::CollisionObject<S>* o2, void* data) {
  auto* q = static_cast<AnyCollision*>(data);
  if (q->hit) return true;
  if (q->planar) {
    q->hit = signedDistanceToShape(*q->footprint, obstacleOf(o1, o2)) < 0.0;
  } else {
    fcl::CollisionResult<S> result;
    fcl::collide(o1, o2, q->request, result);
    q->hit = result.isCollision();
  }
  return q->hit;
}

struct NearestDistance {
  const PlacedFootprint* footprint = nullptr;
  bool planar = true;
  fcl::DistanceRequest<S> request{false, false, 0.0, 0.0, kGjkTolerance};
  double min_distance = kInf;
};

bool nearestDistanceCallback(fcl::CollisionObject<S>* o1, fcl::CollisionObject<S>* o2, void* data,
                             S& dist) {
  auto* q = static_cast<NearestDistance*>(data);
  double d = 0.0;
  if (q->planar) {
    d = signedDistanceToShape(*q->footprint, obstacleOf(o1, o2));
  } else {
    fcl::DistanceResult<S> result;
    d = fcl::distance(o1, o2, q->request, result);
  }
  q->min_distance = std::min(q->min_distance, d);
  dist = q->min_distance;
  return dist <= 0.0;
}

struct DeepestPenetration {
  const PlacedFootprint* footprint = nullptr;
  double min_signed = kInf;
};

/// Visits every obstacle whose AABB overlaps the footprint's and keeps the exact planar
/// signed distance: the overlapping obstacles are all among them.
bool deepestPenetrationCallback(fcl::CollisionObject<S>* o1, fcl::CollisionObject<S>* o2,
                                void* data) {
  auto* q = static_cast<DeepestPenetration*>(data);
  q->min_signed = std::min(q->min_signed, signedDistanceToShape(*q->footprint, obstacleOf(o1, o2)));
  return false;
}

void requirePositiveFinite(double value, const std::string& field) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw core::InputError(field + " must be positive and finite, got " + std::to_string(value));
}

void validateShape(const Shape& shape, std::size_t k) {
  const std::string name = "shapes[" + std::to_string(k) + "]";
  if (const auto* c = std::get_if<Circle>(&shape)) {
    if (!std::isfinite(c->center.x) || !std::isfinite(c->center.y))
      throw core::InputError(name + ".center must be finite");
    requirePositiveFinite(c->radius, name + ".radius");
    return;
  }
  const Box& b = std::get<Box>(shape);
  if (!std::isfinite(b.center.x) || !std::isfinite(b.center.y) || !std::isfinite(b.yaw))
    throw core::InputError(name + ".center and .yaw must be finite");
  requirePositiveFinite(b.half_extents.x, name + ".half_extents.x");
  requirePositiveFinite(b.half_extents.y, name + ".half_extents.y");
}

void requireFinitePose(const Pose2D& pose, const char* what) {
  if (!isFinite(pose))
    throw core::InputError(std::string("collision query: ") + what + " must be finite");
}

}  // namespace

// -----------------------------------------------------------------------------------------------

std::vector<CellBlock> mergeBlockedCells(const OccupancyGrid& grid, bool unknown_is_occupied) {
  const int w = grid.width(), h = grid.height();
  std::vector<char> open(grid.cells().size(), 0);  // blocked and not yet covered
  for (std::size_t k = 0; k < open.size(); ++k) {
    const CellState s = grid.cells()[k];
    open[k] = s == CellState::Occupied || (unknown_is_occupied && s == CellState::Unknown);
  }
  const auto isOpen = [&](int i, int j) { return open[grid.index(i, j)] != 0; };
  const auto rowOpen = [&](int i, int j, int width) {
    for (int k = 0; k < width; ++k)
      if (!isOpen(i + k, j)) return false;
    return true;
  };
  const auto columnOpen = [&](int i, int j, int height) {
    for (int k = 0; k < height; ++k)
      if (!isOpen(i, j + k)) return false;
    return true;
  };
  std::vector<CellBlock> blocks;
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      if (!isOpen(i, j)) continue;
      CellBlock across{i, j, 1, 1};  // along the row first, then up
      while (i + across.width < w && isOpen(i + across.width, j)) ++across.width;
      while (j + across.height < h && rowOpen(i, j + across.height, across.width)) ++across.height;
      CellBlock up{i, j, 1, 1};  // up the column first, then right
      while (j + up.height < h && isOpen(i, j + up.height)) ++up.height;
      while (i + up.width < w && columnOpen(i + up.width, j, up.height)) ++up.width;
      const CellBlock& b = up.width * up.height > across.width * across.height ? up : across;
      for (int jj = b.j; jj < b.j + b.height; ++jj)
        for (int ii = b.i; ii < b.i + b.width; ++ii) open[grid.index(ii, jj)] = 0;
      blocks.push_back(b);
    }
  }
  return blocks;
}

struct CollisionWorld::Impl {
  Footprint footprint;
  CollisionConfig config;
  Vec2 grid_lo{};
  Vec2 grid_hi{};
  std::vector<Shape> obstacles;  // planar description of each FCL object, its user data
  std::vector<std::unique_ptr<PlanarObject>> objects;
  std::unique_ptr<fcl::DynamicAABBTreeCollisionManager<S>> manager;  // after `objects`

  bool planar() const { return config.narrowphase == Narrowphase::Planar; }

  /// A fresh FCL object per query: its constructor writes the geometry's local AABB, so a
  /// shared one would make concurrent const queries race.
  PlanarObject queryObject(const PlacedFootprint& f) const {
    const double h = config.wall_height;
    std::shared_ptr<fcl::CollisionGeometry<S>> geometry;
    if (f.circle)
      geometry = std::make_shared<fcl::Cylinder<S>>(f.radius, h);
    else
      geometry = std::make_shared<fcl::Box<S>>(2.0 * f.half.x, 2.0 * f.half.y, h);
    return PlanarObject(std::move(geometry), f.pose, f.aabbHalf(), h);
  }

  double analyticSignedDistance(const PlacedFootprint& f,
                                std::span<const AgentState> agents) const {
    double best = signedDistanceToAgents(f, agents);
    if (config.outside_is_occupied)
      best = std::min(best, signedDistanceToOutside(f, grid_lo, grid_hi));
    return best;
  }

  double signedClearance(const Pose2D& pose, std::span<const AgentState> agents) const {
    const PlacedFootprint f = place(footprint, pose);
    double best = analyticSignedDistance(f, agents);
    if (objects.empty()) return best;
    PlanarObject query = queryObject(f);
    NearestDistance nearest{&f, planar()};
    manager->distance(&query, &nearest, nearestDistanceCallback);
    if (nearest.min_distance > 0.0) return std::min(best, nearest.min_distance);
    DeepestPenetration deepest{&f};
    manager->collide(&query, &deepest, deepestPenetrationCallback);
    return std::min({best, deepest.min_signed, 0.0});
  }

  template <class PoseAt>
  std::optional<double> advance(PoseAt pose_at, double robot_speed_bound,
                                std::span<const AgentState> agents, double duration) const {
    double agent_speed = 0.0;
    for (const AgentState& a : agents) agent_speed = std::max(agent_speed, a.velocity.norm());
    const double bound = robot_speed_bound + agent_speed * duration;
    std::vector<AgentState> moved(agents.begin(), agents.end());
    double s = 0.0;
    for (;;) {
      for (std::size_t k = 0; k < moved.size(); ++k)
        moved[k].position = agents[k].position + (s * duration) * agents[k].velocity;
      const double c = signedClearance(pose_at(s), moved);
      if (c <= config.sweep_tolerance) return s;
      if (s >= 1.0 || bound <= 0.0) return std::nullopt;
      s = std::min(1.0, s + c / bound);
    }
  }

  /// Rotation moves a circle footprint nowhere; a rectangle's points by up to r_bound |dtheta|.
  double rotationArm() const {
    return footprint.kind == Footprint::Kind::Circle ? 0.0 : footprint.boundingRadius();
  }
};

CollisionWorld::CollisionWorld(const OccupancyGrid& grid, std::vector<Shape> shapes,
                               Footprint footprint, CollisionConfig config)
    : impl_(std::make_unique<Impl>()) {
  if (grid.width() <= 0 || grid.height() <= 0)
    throw core::InputError("collision world: the grid is empty");
  footprint.validate();
  config.validate();
  for (std::size_t k = 0; k < shapes.size(); ++k) validateShape(shapes[k], k);

  Impl& m = *impl_;
  m.footprint = footprint;
  m.config = config;
  m.grid_lo = grid.origin();
  m.grid_hi = grid.maxCorner();

  const double r = grid.resolution();
  const std::vector<CellBlock> blocks = mergeBlockedCells(grid, config.unknown_is_occupied);
  m.obstacles.reserve(blocks.size() + shapes.size());
  for (const CellBlock& b : blocks) {
    const Vec2 half{0.5 * b.width * r, 0.5 * b.height * r};
    const Vec2 lo = grid.origin() + r * Vec2{static_cast<double>(b.i), static_cast<double>(b.j)};
    m.obstacles.push_back(Box{lo + half, half, 0.0});
  }
  for (Shape& s : shapes) m.obstacles.push_back(std::move(s));

  m.objects.reserve(m.obstacles.size());
  std::vector<fcl::CollisionObject<S>*> raw;
  raw.reserve(m.obstacles.size());
  for (Shape& s : m.obstacles) {
    const Vec2 c = std::visit([](const auto& shape) { return shape.center; }, s);
    const double yaw = std::holds_alternative<Box>(s) ? std::get<Box>(s).yaw : 0.0;
    auto object = std::make_unique<PlanarObject>(
        fclGeometry(s, config.wall_height), Pose2D{c.x, c.y, yaw}, aabbHalf(s), config.wall_height);
    object->setUserData(&s);
    raw.push_back(object.get());
    m.objects.push_back(std::move(object));
  }
  m.manager = std::make_unique<fcl::DynamicAABBTreeCollisionManager<S>>();
  m.manager->registerObjects(raw);
  m.manager->setup();
}

CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

bool CollisionWorld::collides(const Pose2D& pose, std::span<const AgentState> agents) const {
  requireFinitePose(pose, "pose");
  const Impl& m = *impl_;
  const PlacedFootprint f = place(m.footprint, pose);
  if (m.analyticSignedDistance(f, agents) < 0.0) return true;
  if (m.objects.empty()) return false;
  PlanarObject query = m.queryObject(f);
  AnyCollision any{&f, m.planar()};
  m.manager->collide(&query, &any, anyCollisionCallback);
  return any.hit;
}

double CollisionWorld::clearance(const Pose2D& pose, std::span<const AgentState> agents) const {
  requireFinitePose(pose, "pose");
  return impl_->signedClearance(pose, agents);
}

std::optional<double> CollisionWorld::sweep(const Pose2D& a, const Pose2D& b,
                                            std::span<const AgentState> agents,
                                            double duration) const {
  requireFinitePose(a, "sweep start");
  requireFinitePose(b, "sweep end");
  if (!(duration >= 0.0) || !std::isfinite(duration))
    throw core::InputError("collision sweep: duration must be >= 0 and finite, got " +
                           std::to_string(duration));
  const Vec2 dp = b.position() - a.position();
  const double dtheta = wrapAngle(b.theta - a.theta);
  const auto pose_at = [&](double s) {
    return Pose2D{a.x + s * dp.x, a.y + s * dp.y, wrapAngle(a.theta + s * dtheta)};
  };
  const double bound = dp.norm() + impl_->rotationArm() * std::abs(dtheta);
  return impl_->advance(pose_at, bound, agents, duration);
}

std::optional<double> CollisionWorld::sweepArc(const Pose2D& start, const Twist& twist, double dt,
                                               std::span<const AgentState> agents) const {
  requireFinitePose(start, "sweep start");
  if (!isFinite(twist)) throw core::InputError("collision sweep: twist must be finite");
  if (!(dt >= 0.0) || !std::isfinite(dt))
    throw core::InputError("collision sweep: dt must be >= 0 and finite, got " +
                           std::to_string(dt));
  const auto pose_at = [&](double s) { return integrateUnicycle(start, twist, s * dt); };
  const double bound = (std::abs(twist.v) + impl_->rotationArm() * std::abs(twist.w)) * dt;
  return impl_->advance(pose_at, bound, agents, dt);
}

std::size_t CollisionWorld::obstacleCount() const {
  return impl_->objects.size();
}

const Footprint& CollisionWorld::footprint() const {
  return impl_->footprint;
}

const CollisionConfig& CollisionWorld::config() const {
  return impl_->config;
}

}  // namespace hybridnav::world
