#include "hybridnav/planning/waypoint_handoff.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "hybridnav/core/error.hpp"

namespace hybridnav::planning {
namespace {

using world::Pose2D;
using world::Vec2;

/// Closest point parameter t in [0, 1] on segment ab to p.
double project(Vec2 a, Vec2 b, Vec2 p) {
  const Vec2 d = b - a;
  const double len2 = d.squaredNorm();
  return len2 > 0.0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
}

}  // namespace

void WaypointConfig::validate() const {
  if (!(spacing > 0.0) || !std::isfinite(spacing))
    throw core::InputError("waypoints.spacing must be positive, got " + std::to_string(spacing));
  if (!(switch_radius >= 0.0) || !std::isfinite(switch_radius))
    throw core::InputError("waypoints.switch_radius must be non-negative, got " +
                           std::to_string(switch_radius));
}

WaypointHandoff::WaypointHandoff(const std::vector<Pose2D>& path, WaypointConfig config)
    : config_(config) {
  config_.validate();
  if (path.empty()) return;
  waypoints_.push_back(path.front());
  arc_.push_back(0.0);
  double total = 0.0, next_mark = config_.spacing;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const Vec2 a = path[k - 1].position(), b = path[k].position();
    const double len = world::distance(a, b);
    if (len <= 0.0) continue;
    const double heading = std::atan2(b.y - a.y, b.x - a.x);
    while (next_mark < total + len - 1e-9) {
      const double f = (next_mark - total) / len;
      const Vec2 p = a + f * (b - a);
      waypoints_.push_back({p.x, p.y, heading});
      arc_.push_back(next_mark);
      next_mark += config_.spacing;
    }
    total += len;
  }
  if (total > arc_.back() + 1e-9 || waypoints_.size() == 1) {
    waypoints_.push_back(path.back());
    arc_.push_back(total);
  } else {
    waypoints_.back() = path.back();
  }
  if (waypoints_.size() > 1 && arc_.back() == 0.0) {  // degenerate path: a single point
    waypoints_.erase(waypoints_.begin());
    arc_.erase(arc_.begin());
  }
  // The first waypoint is the start itself: track the one after it.
  current_ = waypoints_.size() > 1 ? 1 : 0;
}

std::size_t WaypointHandoff::update(const Pose2D& robot) {
  if (waypoints_.size() < 2) return current_;
  const Vec2 p = robot.position();
  // Forward-only projection: search segments from the last one, stop when the path has
  // moved clearly farther away than the best so far (so a loop in the path is not skipped).
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_seg = segment_;
  double best_s = progress_;
  for (std::size_t k = segment_; k + 1 < waypoints_.size(); ++k) {
    const Vec2 a = waypoints_[k].position(), b = waypoints_[k + 1].position();
    const double t = project(a, b, p);
    const double d = world::distance(a + t * (b - a), p);
    if (d < best) {
      best = d;
      best_seg = k;
      best_s = arc_[k] + t * (arc_[k + 1] - arc_[k]);
    }
    if (arc_[k] - best_s > 2.0 * best + 2.0 * config_.spacing) break;
  }
  segment_ = best_seg;
  progress_ = std::max(progress_, best_s);
  const std::size_t last = waypoints_.size() - 1;
  while (current_ < last &&
         (arc_[current_] <= progress_ + 1e-9 ||
          world::distance(waypoints_[current_].position(), p) < config_.switch_radius))
    ++current_;
  return current_;
}

double WaypointHandoff::distanceToPath(Vec2 p) const {
  if (waypoints_.empty()) return std::numeric_limits<double>::infinity();
  double best = world::distance(waypoints_.front().position(), p);
  for (std::size_t k = 0; k + 1 < waypoints_.size(); ++k) {
    const Vec2 a = waypoints_[k].position(), b = waypoints_[k + 1].position();
    best = std::min(best, world::distance(a + project(a, b, p) * (b - a), p));
  }
  return best;
}

}  // namespace hybridnav::planning
