#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "hybridnav/core/error.hpp"
#include "hybridnav/planning/local_controller.hpp"
#include "hybridnav/world/diff_drive.hpp"

namespace hybridnav::planning {
namespace {

using world::Pose2D;
using world::Twist;
using world::Vec2;

constexpr double kMaxTrackHorizon = 60.0;  // s: bounds the rollout loop

void requirePositive(double v, const std::string& field) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw core::InputError(field + " must be positive, got " + std::to_string(v));
}

/// Scan hits as points in the robot frame (dead and max-range beams dropped), at most n.
std::vector<Vec2> scanPoints(const Observation& o, int n) {
  std::vector<Vec2> pts;
  const int beams = static_cast<int>(o.scan.size());
  const int stride = std::max(1, beams / std::max(1, n));
  for (int k = 0; k < beams; k += stride) {
    const double r = o.scan[k];
    if (!(r > 0.0) || r >= o.lidar.max_range - 1e-6) continue;
    const double a = o.lidar.beamAngle(k);
    pts.push_back(o.lidar.mount.transform({r * std::cos(a), r * std::sin(a)}));
  }
  return pts;
}

/// A tracked obstacle in the robot frame: position (m), velocity (m/s), radius plus margin.
struct Mover {
  Vec2 position;
  Vec2 velocity;
  double reach;
};

std::vector<Mover> movers(const Observation& o, double margin) {
  std::vector<Mover> out;
  const double c = std::cos(o.pose.theta), s = std::sin(o.pose.theta);
  for (const mapping::Track& t : o.tracks)
    out.push_back({o.pose.inverseTransform(t.position),
                   {c * t.velocity.x + s * t.velocity.y, -s * t.velocity.x + c * t.velocity.y},
                   t.radius + margin});
  return out;
}

/// How a rollout went: its end pose and smallest clearance; whether it hit a scan point; when
/// it first came within reach of a mover (s, infinity when never).
struct Rollout {
  Pose2D end;
  double clearance;
  bool blocked = false;
  double meets = std::numeric_limits<double>::infinity();
};

/// Rolls `twist` out from the robot frame's origin for `steps` of dt against the scan points
/// and the movers at each step's time, then holds the end pose against the movers until
/// `mover_steps`; coming within `keep` of a scan point blocks it, of a mover sets `meets`.
Rollout rollout(Twist twist, int steps, int mover_steps, double dt, const std::vector<Vec2>& pts,
                const std::vector<Mover>& movers, double keep, double clearance) {
  Rollout r{{}, clearance};
  for (int s = 0; s < std::max(steps, mover_steps); ++s) {
    if (s < steps) {
      r.end = world::integrateUnicycle(r.end, twist, dt);
      for (const Vec2& q : pts) {
        const double d = world::distance(r.end.position(), q);
        r.blocked = r.blocked || d < keep;
        r.clearance = std::min(r.clearance, d);
      }
      if (r.blocked) return r;
    } else if (r.meets < std::numeric_limits<double>::infinity()) {
      break;
    }
    const double tau = (s + 1) * dt;
    for (const Mover& m : movers) {
      const double d = world::distance(r.end.position(), m.position + tau * m.velocity) - m.reach;
      if (d < keep) r.meets = std::min(r.meets, tau);
      if (s < steps) r.clearance = std::min(r.clearance, d);
    }
  }
  return r;
}

}  // namespace

void PurePursuitConfig::validate() const {
  requirePositive(v_max, "pure_pursuit.v_max");
  requirePositive(w_max, "pure_pursuit.w_max");
  requirePositive(rotate_threshold, "pure_pursuit.rotate_threshold");
  if (!(slow_radius >= 0.0) || !(stop_distance >= 0.0))
    throw core::InputError("pure_pursuit: slow_radius and stop_distance must be >= 0");
}

PurePursuit::PurePursuit(PurePursuitConfig config) : config_(config) {
  config_.validate();
}

Twist PurePursuit::command(const Observation& o) {
  const Vec2 local = o.pose.inverseTransform(o.waypoint.position());
  const double L = local.norm();
  if (L < 1e-6) return {};
  const double alpha = std::atan2(local.y, local.x);
  if (std::abs(alpha) > config_.rotate_threshold) return {0.0, std::copysign(config_.w_max, alpha)};
  double v = config_.v_max * std::cos(alpha);
  const double to_goal = world::distance(o.pose.position(), o.goal.position());
  if (o.final_waypoint && config_.slow_radius > 0.0)
    v *= std::clamp(to_goal / config_.slow_radius, 0.2, 1.0);
  if (config_.stop_distance > 0.0) {
    for (std::size_t k = 0; k < o.scan.size(); ++k) {
      const double a =
          world::wrapAngle(o.lidar.mount.theta + o.lidar.beamAngle(static_cast<int>(k)));
      if (std::abs(a) < world::kPi / 6 && o.scan[k] > 0.0f && o.scan[k] < config_.stop_distance)
        v = 0.0;
    }
  }
  double w = v * 2.0 * std::sin(alpha) / L;
  if (v == 0.0) w = std::clamp(2.0 * alpha, -config_.w_max, config_.w_max);
  return {v, std::clamp(w, -config_.w_max, config_.w_max)};
}

void DwaConfig::validate() const {
  limits.validate();
  requirePositive(robot_radius, "dwa.robot_radius");
  requirePositive(horizon, "dwa.horizon");
  requirePositive(sim_dt, "dwa.sim_dt");
  if (v_samples < 2 || w_samples < 2)
    throw core::InputError("dwa: v_samples and w_samples must be >= 2");
  if (!(safety_margin >= 0.0)) throw core::InputError("dwa.safety_margin must be >= 0");
  requirePositive(clearance_cap, "dwa.clearance_cap");
  if (max_points < 1) throw core::InputError("dwa.max_points must be >= 1");
  if (!(track_margin >= 0.0) || !std::isfinite(track_margin))
    throw core::InputError("dwa.track_margin must be >= 0, got " + std::to_string(track_margin));
  if (!(track_horizon >= 0.0) || !(track_horizon <= kMaxTrackHorizon))
    throw core::InputError("dwa.track_horizon must be in [0, " + std::to_string(kMaxTrackHorizon) +
                           "] s, got " + std::to_string(track_horizon));
}

Dwa::Dwa(DwaConfig config) : config_(config) {
  config_.validate();
}

Twist Dwa::command(const Observation& o) {
  const world::DiffDriveLimits& lim = config_.limits;
  const std::vector<Vec2> pts = scanPoints(o, config_.max_points);
  const std::vector<Mover> tracked = movers(o, config_.track_margin);
  const Vec2 target = o.pose.inverseTransform(o.waypoint.position());
  const double d0 = target.norm();
  // The dynamic window: reachable within one control period.
  const double dv = lim.a_max > 0.0 ? lim.a_max * o.dt : lim.v_max - lim.v_min;
  const double dw = lim.alpha_max > 0.0 ? lim.alpha_max * o.dt : 2.0 * lim.w_max;
  const double v_lo = std::max(lim.v_min, o.twist.v - dv),
               v_hi = std::min(lim.v_max, o.twist.v + dv);
  const double w_lo = std::max(-lim.w_max, o.twist.w - dw),
               w_hi = std::min(lim.w_max, o.twist.w + dw);
  const double keep = config_.robot_radius + config_.safety_margin;
  const int steps = std::max(1, static_cast<int>(std::round(config_.horizon / config_.sim_dt)));
  const int track_steps = static_cast<int>(std::round(config_.track_horizon / config_.sim_dt));

  double best_score = -std::numeric_limits<double>::infinity();
  Twist best{0.0, std::clamp(std::atan2(target.y, target.x), w_lo, w_hi)};  // no safe option: turn
  // When every candidate meets a track: the one that meets it last, then the best scored.
  std::pair<double, double> least_bad{0.0, -std::numeric_limits<double>::infinity()};
  Twist yield = best;
  for (int a = 0; a < config_.v_samples; ++a) {
    const double v = v_lo + (v_hi - v_lo) * a / (config_.v_samples - 1);
    for (int b = 0; b < config_.w_samples; ++b) {
      const double w = w_lo + (w_hi - w_lo) * b / (config_.w_samples - 1);
      const Rollout r = rollout({v, w}, steps, tracked.empty() ? 0 : track_steps, config_.sim_dt,
                                pts, tracked, keep, config_.clearance_cap + keep);
      if (r.blocked) continue;
      const Vec2 to_target = target - r.end.position();
      const double heading_error =
          std::abs(world::wrapAngle(std::atan2(to_target.y, to_target.x) - r.end.theta));
      const double score =
          config_.heading_weight * (1.0 - heading_error / world::kPi) +
          config_.clearance_weight * std::min(r.clearance - keep, config_.clearance_cap) /
              config_.clearance_cap +
          config_.velocity_weight * v / lim.v_max +
          config_.progress_weight * (d0 - to_target.norm()) / (lim.v_max * config_.horizon);
      if (r.meets < std::numeric_limits<double>::infinity()) {
        if (std::pair(r.meets, score) > least_bad) {
          least_bad = {r.meets, score};
          yield = {v, w};
        }
      } else if (score > best_score) {
        best_score = score;
        best = {v, w};
      }
    }
  }
  return best_score > -std::numeric_limits<double>::infinity() ? best : yield;
}

}  // namespace hybridnav::planning
