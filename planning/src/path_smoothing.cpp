#include "path_smoothing.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hybridnav::planning::detail {
namespace {

using world::Vec2;

struct Problem {
  const ClearanceField* field = nullptr;
  const SmoothingSettings* settings = nullptr;
  Vec2 first{}, last{};
  std::size_t n = 0;  // points including the fixed endpoints
  std::vector<Vec2> points, grad;
  double best_f = std::numeric_limits<double>::infinity();
  std::vector<double> best_x;
  int evaluations = 0;

  /// Penalty of one point and its gradient (added to g with weight `share`).
  double penalty(Vec2 q, Vec2& g) const {
    const double target = settings->target_clearance;
    const double h = 0.05 * field->resolution();
    const double cap = target + 2.0 * h;
    const double c = field->exact(q, cap);
    g = {0.0, 0.0};
    if (c >= target) return 0.0;
    const double shortfall = target - c;
    const double gx =
        (field->exact({q.x + h, q.y}, cap) - field->exact({q.x - h, q.y}, cap)) / (2 * h);
    const double gy =
        (field->exact({q.x, q.y + h}, cap) - field->exact({q.x, q.y - h}, cap)) / (2 * h);
    const double scale = -2.0 * settings->clearance_weight * shortfall;
    g = {scale * gx, scale * gy};
    return settings->clearance_weight * shortfall * shortfall;
  }

  /// w * |b - a| / (estimate(mid) + cell) and its gradient with respect to a and b.
  double integralTerm(Vec2 a, Vec2 b, Vec2& ga, Vec2& gb) const {
    const double w = settings->objective_clearance_weight;
    const double cell = field->resolution(), h = 0.05 * cell;
    const Vec2 m = 0.5 * (a + b), d = b - a;
    const double l = std::sqrt(d.squaredNorm() + 1e-18);
    const double c = field->estimate(m);
    const double g = 1.0 / (c + cell);
    const Vec2 dc{(field->estimate({m.x + h, m.y}) - field->estimate({m.x - h, m.y})) / (2 * h),
                  (field->estimate({m.x, m.y + h}) - field->estimate({m.x, m.y - h})) / (2 * h)};
    const Vec2 dg = (-g * g) * dc;  // gradient of g with respect to m
    const Vec2 dl = (1.0 / l) * d;  // gradient of l with respect to b
    gb = w * (g * dl + 0.5 * l * dg);
    ga = w * (-g * dl + 0.5 * l * dg);
    return w * l * g;
  }

  double evaluate(const std::vector<double>& x, std::vector<double>& gradient) {
    if (settings->stop && settings->stop()) throw nlopt::forced_stop();
    ++evaluations;
    points.front() = first;
    points.back() = last;
    for (std::size_t k = 1; k + 1 < n; ++k) points[k] = {x[2 * (k - 1)], x[2 * (k - 1) + 1]};
    std::fill(grad.begin(), grad.end(), Vec2{});
    const double eps2 = 1e-18;
    double f = 0.0;
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const Vec2 d = points[k + 1] - points[k];
      const double l = std::sqrt(d.squaredNorm() + eps2);
      f += l;
      grad[k + 1] = grad[k + 1] + (1.0 / l) * d;
      grad[k] = grad[k] - (1.0 / l) * d;
    }
    const double h = settings->spacing;
    const double wc = settings->curvature_weight / (h * h * h);
    for (std::size_t k = 1; k + 1 < n; ++k) {
      const Vec2 s = points[k + 1] - 2.0 * points[k] + points[k - 1];
      f += wc * s.squaredNorm();
      const Vec2 g = (2.0 * wc) * s;
      grad[k + 1] = grad[k + 1] + g;
      grad[k] = grad[k] - 2.0 * g;
      grad[k - 1] = grad[k - 1] + g;
    }
    Vec2 g;
    for (std::size_t k = 1; k + 1 < n; ++k) {
      f += penalty(points[k], g);
      grad[k] = grad[k] + g;
    }
    // Along each segment at most `target` apart, so that no segment can cut an obstacle corner
    // between two samples that both look clear.
    const double sample = std::max(0.5 * settings->target_clearance, 0.1 * field->resolution());
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const int pieces = std::max(
          2, static_cast<int>(std::ceil(world::distance(points[k], points[k + 1]) / sample)));
      for (int m = 1; m < pieces; ++m) {
        const double t = static_cast<double>(m) / pieces;
        f += penalty(points[k] + t * (points[k + 1] - points[k]), g);
        grad[k] = grad[k] + (1.0 - t) * g;
        grad[k + 1] = grad[k + 1] + t * g;
      }
    }
    if (settings->objective_clearance_weight > 0.0)
      for (std::size_t k = 0; k + 1 < n; ++k) {
        Vec2 ga, gb;
        f += integralTerm(points[k], points[k + 1], ga, gb);
        grad[k] = grad[k] + ga;
        grad[k + 1] = grad[k + 1] + gb;
      }
    if (!gradient.empty())
      for (std::size_t k = 1; k + 1 < n; ++k) {
        gradient[2 * (k - 1)] = grad[k].x;
        gradient[2 * (k - 1) + 1] = grad[k].y;
      }
    if (f < best_f) {
      best_f = f;
      best_x = x;
    }
    return f;
  }
};

double objective(const std::vector<double>& x, std::vector<double>& gradient, void* data) {
  return static_cast<Problem*>(data)->evaluate(x, gradient);
}

}  // namespace

double clearanceIntegral(const std::vector<Vec2>& path, const ClearanceField& field) {
  const double cell = field.resolution();
  double integral = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const Vec2 a = path[k - 1], b = path[k];
    const double length = world::distance(a, b);
    const int pieces = std::max(1, static_cast<int>(std::ceil(length / cell)));
    double sum = 0.0;
    for (int m = 0; m <= pieces; ++m) {
      const double f =
          1.0 / (field.estimate(a + (static_cast<double>(m) / pieces) * (b - a)) + cell);
      sum += (m == 0 || m == pieces) ? 0.5 * f : f;
    }
    integral += sum * length / pieces;
  }
  return integral;
}

std::vector<Vec2> densify(const std::vector<Vec2>& path, double spacing) {
  if (path.size() < 2) return path;
  std::vector<Vec2> out{path.front()};
  for (std::size_t k = 1; k < path.size(); ++k) {
    const Vec2 a = path[k - 1], b = path[k];
    const int pieces = std::max(1, static_cast<int>(std::ceil(world::distance(a, b) / spacing)));
    for (int m = 1; m < pieces; ++m) out.push_back(a + (static_cast<double>(m) / pieces) * (b - a));
    out.push_back(b);
  }
  return out;
}

std::vector<Vec2> pullTaut(const std::vector<Vec2>& path, double spacing,
                           const std::function<bool(Vec2, Vec2)>& visible) {
  const std::vector<Vec2> dense = densify(path, spacing);
  if (dense.size() < 3) return dense;
  const std::size_t last = dense.size() - 1;
  std::vector<Vec2> out{dense.front()};
  std::size_t i = 0;
  while (i < last) {
    std::size_t good = i + 1, step = 1;
    std::size_t bad = last + 1;  // first index known not visible (last + 1: none)
    while (good + step <= last) {
      if (!visible(dense[i], dense[good + step])) {
        bad = good + step;
        break;
      }
      good += step;
      step *= 2;
    }
    if (bad == last + 1 && good < last) {
      if (visible(dense[i], dense[last]))
        good = last;
      else
        bad = last;
    }
    while (bad - good > 1) {
      const std::size_t mid = good + (bad - good) / 2;
      (visible(dense[i], dense[mid]) ? good : bad) = mid;
    }
    out.push_back(dense[good]);
    i = good;
  }
  return out;
}

SmoothingOutcome smoothPath(const std::vector<Vec2>& path, const ClearanceField& field,
                            const SmoothingSettings& settings) {
  SmoothingOutcome out;
  std::vector<Vec2> dense = densify(path, settings.spacing);
  if (dense.size() < 3) {
    out.points = std::move(dense);
    return out;
  }
  Problem problem;
  problem.field = &field;
  problem.settings = &settings;
  problem.n = dense.size();
  problem.first = dense.front();
  problem.last = dense.back();
  problem.points.resize(problem.n);
  problem.grad.resize(problem.n);
  std::vector<double> x(2 * (problem.n - 2));
  for (std::size_t k = 1; k + 1 < problem.n; ++k) {
    x[2 * (k - 1)] = dense[k].x;
    x[2 * (k - 1) + 1] = dense[k].y;
  }
  problem.best_x = x;

  nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(x.size()));
  opt.set_min_objective(objective, &problem);
  // NLopt's default L-BFGS memory grows with the problem (up to n vectors): on a guided path of
  // a few hundred vertices its bookkeeping took 97 % of the smoothing. Ten pairs is the usual
  // L-BFGS memory (Nocedal & Wright) and keeps an iteration O(n).
  opt.set_vector_storage(10);
  opt.set_maxeval(settings.max_evaluations);
  opt.set_maxtime(std::max(settings.max_time_s, 1e-3));
  opt.set_ftol_rel(1e-9);
  double fmin = 0.0;
  try {
    opt.optimize(x, fmin);
  } catch (const std::runtime_error&) {
    // nlopt::roundoff_limited, nlopt::forced_stop or a generic failure: keep the best point seen.
  }
  out.evaluations = problem.evaluations;
  out.points = std::move(dense);
  for (std::size_t k = 1; k + 1 < problem.n; ++k)
    out.points[k] = {problem.best_x[2 * (k - 1)], problem.best_x[2 * (k - 1) + 1]};
  return out;
}

}  // namespace hybridnav::planning::detail
