#include "hybridnav/world/scoring.hpp"
#include "hybridnav/world/numbers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string>

#include "hybridnav/core/atomic_file.hpp"
#include "hybridnav/core/error.hpp"

namespace hybridnav::world {
namespace {

void requireNonNegative(double v, const char* field) {
  if (!(v >= 0.0) || !std::isfinite(v))
    throw core::InputError(std::string("score.") + field + " must be non-negative, got " +
                           std::to_string(v));
}

/// Mean |d/dt| of a sampled signal (finite differences over the sample times).
double meanAbsDerivative(const std::vector<double>& values, const std::vector<double>& times) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = 1; k < values.size(); ++k) {
    const double dt = times[k] - times[k - 1];
    if (dt <= 0.0) continue;
    sum += std::abs(values[k] - values[k - 1]) / dt;
    ++n;
  }
  return n ? sum / n : 0.0;
}

std::vector<double> derivative(const std::vector<double>& values, const std::vector<double>& times,
                               std::vector<double>& mid) {
  std::vector<double> d;
  mid.clear();
  for (std::size_t k = 1; k < values.size(); ++k) {
    const double dt = times[k] - times[k - 1];
    if (dt <= 0.0) continue;
    d.push_back((values[k] - values[k - 1]) / dt);
    mid.push_back(0.5 * (times[k] + times[k - 1]));
  }
  return d;
}

}  // namespace

void ScoreConfig::validate() const {
  requireNonNegative(contact_tolerance, "contact_tolerance");
  if (max_collisions < 1)
    throw core::InputError("score.max_collisions must be >= 1, got " +
                           std::to_string(max_collisions));
  requireNonNegative(collision_penalty, "collision_penalty");
  if (!(free_ratio >= 1.0) || !(max_ratio > free_ratio) || !std::isfinite(max_ratio))
    throw core::InputError("score: need 1 <= free_ratio < max_ratio, got " +
                           std::to_string(free_ratio) + " and " + std::to_string(max_ratio));
  if (!(barn_speed > 0.0)) throw core::InputError("score.barn_speed must be positive");
}

double navigationScore(bool goal_reached, int collisions, double distance, double reference,
                       const ScoreConfig& config) {
  if (!goal_reached || collisions >= config.max_collisions) return 0.0;
  double f = 1.0;
  if (reference > 0.0) {
    const double ratio = distance / reference;
    if (ratio > config.max_ratio) return 0.0;
    if (ratio > config.free_ratio)
      f = (config.max_ratio - ratio) / (config.max_ratio - config.free_ratio);
  }
  return 100.0 * std::max(0.0, 1.0 - config.collision_penalty * collisions) * f;
}

double splScore(bool success, double distance, double shortest) {
  if (!success || !(shortest > 0.0)) return 0.0;
  return shortest / std::max(shortest, distance);
}

double barnScore(bool success, double time, double reference, double k, double v_ref) {
  if (!success || !(reference > 0.0)) return 0.0;
  const double t_opt = reference / v_ref;
  return t_opt / std::clamp(time, k * t_opt, 8.0 * t_opt);
}

TrajectoryScore scoreTrajectory(const Scene& scene, std::span<const TimedPose> trajectory,
                                std::optional<double> reference, const ScoreConfig& config,
                                std::span<const std::vector<AgentState>> agents,
                                std::optional<double> spl_reference) {
  config.validate();
  if (spl_reference && !(std::isfinite(*spl_reference) && *spl_reference >= 0.0))
    throw core::InputError("score: the SPL reference length must be finite and non-negative");
  if (trajectory.empty()) throw core::InputError("score: the trajectory has no samples");
  if (!agents.empty() && agents.size() != trajectory.size())
    throw core::InputError("score: " + std::to_string(agents.size()) + " agent samples for " +
                           std::to_string(trajectory.size()) + " poses");
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    if (!isFinite(trajectory[k].pose) || !std::isfinite(trajectory[k].t))
      throw core::InputError("score: sample " + std::to_string(k) + " is not finite");
    if (k && trajectory[k].t < trajectory[k - 1].t)
      throw core::InputError("score: time goes backwards at sample " + std::to_string(k));
  }
  const CollisionWorld world(*scene.grid, scene.shapes, scene.robot.footprint);
  auto agentsAt = [&](std::size_t k) {
    return agents.empty() ? std::span<const AgentState>() : std::span<const AgentState>(agents[k]);
  };

  TrajectoryScore s;
  s.reference_length = reference ? reference : scene.reference_length;
  double clearance_sum = 0.0;
  s.min_clearance = std::numeric_limits<double>::infinity();
  bool in_contact = false;
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    const Pose2D& p = trajectory[k].pose;
    const double c = world.clearance(p, agentsAt(k));
    clearance_sum += std::isfinite(c) ? c : 0.0;
    s.min_clearance = std::min(s.min_clearance, c);
    bool contact = c <= config.contact_tolerance;
    std::optional<Vec2> where;
    if (contact) where = p.position();
    if (k > 0) {
      const Pose2D& a = trajectory[k - 1].pose;
      s.distance += distance(a.position(), p.position());
      // Swept contact between the samples, agents as they were at the earlier sample.
      const auto f = world.sweep(a, p, agentsAt(k - 1), trajectory[k].t - trajectory[k - 1].t);
      if (f) {
        contact = true;
        where = Vec2{a.x + *f * (p.x - a.x), a.y + *f * (p.y - a.y)};
      }
    }
    if (contact && !in_contact) {
      ++s.collisions;
      s.contacts.push_back(*where);
    }
    in_contact = contact;
  }
  s.mean_clearance = clearance_sum / static_cast<double>(trajectory.size());
  s.time = trajectory.back().t - trajectory.front().t;
  s.goal_reached =
      distance(trajectory.back().pose.position(), scene.goal.position()) <= scene.goal_tolerance;
  s.timed_out = !s.goal_reached && s.time >= scene.time_limit - 1e-9;
  s.success = s.goal_reached && s.collisions == 0;
  const double ref = s.reference_length.value_or(0.0);
  if (ref > 0.0) s.length_ratio = s.distance / ref;
  s.spl_reference_length = spl_reference ? spl_reference : s.reference_length;
  s.spl = splScore(s.success, s.distance, s.spl_reference_length.value_or(0.0));
  s.navigation_score = navigationScore(s.goal_reached, s.collisions, s.distance, ref, config);
  s.barn_score_k2 = barnScore(s.success, s.time, ref, 2.0, config.barn_speed);
  s.barn_score_k4 = barnScore(s.success, s.time, ref, 4.0, config.barn_speed);

  // Smoothness from the sampled poses: angular acceleration and linear jerk.
  std::vector<double> times, heading, speed;
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    times.push_back(trajectory[k].t);
    heading.push_back(k ? heading.back() +
                              wrapAngle(trajectory[k].pose.theta - trajectory[k - 1].pose.theta)
                        : trajectory[k].pose.theta);
  }
  std::vector<double> t1, t2;
  const std::vector<double> w = derivative(heading, times, t1);
  s.mean_abs_angular_acceleration = meanAbsDerivative(w, t1);
  std::vector<double> xs, ys;
  for (const auto& tp : trajectory) {
    xs.push_back(tp.pose.x);
    ys.push_back(tp.pose.y);
  }
  const std::vector<double> vx = derivative(xs, times, t1), vy = derivative(ys, times, t1);
  for (std::size_t k = 0; k < vx.size(); ++k) speed.push_back(std::hypot(vx[k], vy[k]));
  const std::vector<double> acc = derivative(speed, t1, t2);
  s.mean_abs_jerk = meanAbsDerivative(acc, t2);
  return s;
}

std::vector<TimedPose> loadTrajectoryCsv(const std::filesystem::path& path) {
  return parseTrajectoryCsv(core::readFile(path), path.string());
}

std::vector<TimedPose> parseTrajectoryCsv(std::string_view text, const std::string& source) {
  std::istringstream in{std::string(text)};
  std::string line;
  int line_no = 0;
  int col_t = -1, col_x = -1, col_y = -1, col_theta = -1;
  auto split = [](const std::string& l) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream s(l);
    while (std::getline(s, cell, ',')) {
      cell.erase(0, cell.find_first_not_of(" \t\r"));
      cell.erase(cell.find_last_not_of(" \t\r") + 1);
      cells.push_back(cell);
    }
    return cells;
  };
  std::vector<TimedPose> out;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r" || line[0] == '#') continue;
    const auto cells = split(line);
    if (col_t < 0) {
      for (int c = 0; c < static_cast<int>(cells.size()); ++c) {
        if (cells[c] == "t" || cells[c] == "time") col_t = c;
        if (cells[c] == "x") col_x = c;
        if (cells[c] == "y") col_y = c;
        if (cells[c] == "theta" || cells[c] == "yaw") col_theta = c;
      }
      if (col_t < 0 || col_x < 0 || col_y < 0)
        throw core::InputError(source + ":" + std::to_string(line_no) +
                               ": header must name columns t, x, y (and optionally theta)");
      continue;
    }
    auto number = [&](int c, const char* name) {
      if (c >= static_cast<int>(cells.size()))
        throw core::InputError(source + ":" + std::to_string(line_no) + ": missing column '" +
                               name + "'");
      const std::optional<double> v = parseDecimal(cells[c]);
      if (!v)
        throw core::InputError(source + ":" + std::to_string(line_no) + ": column '" + name +
                               "' is not a finite number: " + core::quote(cells[c]));
      return *v;
    };
    TimedPose p;
    p.t = number(col_t, "t");
    p.pose.x = number(col_x, "x");
    p.pose.y = number(col_y, "y");
    p.pose.theta = col_theta >= 0 ? wrapAngle(number(col_theta, "theta")) : 0.0;
    out.push_back(p);
  }
  if (out.empty()) throw core::InputError(source + ": no trajectory samples");
  if (col_theta < 0)  // headings from the direction of travel
    for (std::size_t k = 0; k < out.size(); ++k) {
      const std::size_t a = k ? k - 1 : 0, b = k + 1 < out.size() ? k + 1 : k;
      if (a != b)
        out[k].pose.theta =
            std::atan2(out[b].pose.y - out[a].pose.y, out[b].pose.x - out[a].pose.x);
    }
  return out;
}

void saveTrajectoryCsv(const std::filesystem::path& path, std::span<const TimedPose> trajectory,
                       std::span<const Twist> twists) {
  std::string text = twists.empty() ? "t,x,y,theta\n" : "t,x,y,theta,v,w\n";
  char buf[160];
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    const auto& p = trajectory[k];
    if (twists.empty())
      std::snprintf(buf, sizeof buf, "%.4f,%.6f,%.6f,%.6f\n", p.t, p.pose.x, p.pose.y,
                    p.pose.theta);
    else
      std::snprintf(buf, sizeof buf, "%.4f,%.6f,%.6f,%.6f,%.5f,%.5f\n", p.t, p.pose.x, p.pose.y,
                    p.pose.theta, k < twists.size() ? twists[k].v : 0.0,
                    k < twists.size() ? twists[k].w : 0.0);
    text += buf;
  }
  core::writeFileAtomic(path, text);
}

}  // namespace hybridnav::world
