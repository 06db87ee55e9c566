#include "ompl_guidance.hpp"

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "hybridnav/core/error.hpp"
#include "hybridnav/planning/ompl_guidance.hpp"
#include "ompl_components.hpp"

namespace hybridnav::planning {
using world::Vec2;
namespace ob = ompl::base;
namespace detail {
namespace {

constexpr int kTubeTries = 32;  // tube draws per informed request before OMPL's sampler takes over
constexpr std::size_t kMaxSamples = 1u << 24;  // bound of sampleGuidedPositions

void setPosition(ob::State* s, Vec2 p, bool is_r2, ompl::RNG& rng) {
  if (is_r2) {
    auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    v->values[0] = p.x;
    v->values[1] = p.y;
    return;
  }
  auto* v = s->as<ob::SE2StateSpace::StateType>();
  v->setXY(p.x, p.y);
  v->setYaw(rng.uniformReal(-world::kPi, world::kPi));
}

class GuidedStateSampler final : public ob::StateSampler {
 public:
  GuidedStateSampler(const ob::StateSpace* space, std::shared_ptr<const Tube> tube, double fraction,
                     bool is_r2)
      : ob::StateSampler(space),
        base_(space->allocDefaultStateSampler()),
        tube_(std::move(tube)),
        fraction_(fraction),
        is_r2_(is_r2) {}

  void sampleUniform(ob::State* state) override {
    if (rng_.uniform01() < fraction_)
      setPosition(state, tube_->sample(rng_), is_r2_, rng_);
    else
      base_->sampleUniform(state);
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    base_->sampleUniformNear(state, near, distance);
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double std_dev) override {
    base_->sampleGaussian(state, mean, std_dev);
  }

 private:
  ob::StateSamplerPtr base_;
  std::shared_ptr<const Tube> tube_;
  double fraction_;
  bool is_r2_;
};

class GuidedInformedSampler final : public ob::InformedSampler {
 public:
  GuidedInformedSampler(const ob::ProblemDefinitionPtr& pdef, unsigned int max_calls,
                        ob::InformedSamplerPtr base, std::shared_ptr<const Tube> tube,
                        double fraction, bool is_r2, double bound)
      : ob::InformedSampler(pdef, max_calls),
        base_(std::move(base)),
        tube_(std::move(tube)),
        fraction_(fraction),
        is_r2_(is_r2),
        bound_(std::isfinite(bound) ? ob::Cost(bound) : opt_->infiniteCost()) {}

  bool sampleUniform(ob::State* state, const ob::Cost& max_cost) override {
    return sampleUniform(state, opt_->identityCost(), max_cost);
  }

  bool sampleUniform(ob::State* state, const ob::Cost& min_cost,
                     const ob::Cost& max_cost) override {
    const ob::Cost hi = cap(max_cost);
    // A slice the cap emptied: the whole informed set of the cap instead.
    const ob::Cost lo = opt_->isCostBetterThan(min_cost, hi) ? min_cost : opt_->identityCost();
    if (rng_.uniform01() < fraction_) {
      for (int k = 0; k < kTubeTries; ++k) {
        setPosition(state, tube_->sample(rng_), is_r2_, rng_);
        const ob::Cost h = heuristicSolnCost(state);  // start-to-state + state-to-goal
        if (!opt_->isCostBetterThan(h, lo) && opt_->isCostBetterThan(h, hi)) return true;
      }
    }
    if (opt_->isFinite(hi) || opt_->isFinite(lo)) return base_->sampleUniform(state, lo, hi);
    return base_->sampleUniform(state, hi);
  }

  bool hasInformedMeasure() const override { return base_->hasInformedMeasure(); }
  double getInformedMeasure(const ob::Cost& cost) const override {
    return base_->getInformedMeasure(cap(cost));
  }

 private:
  ob::Cost cap(const ob::Cost& c) const { return opt_->betterCost(c, bound_); }
  ob::InformedSamplerPtr base_;
  std::shared_ptr<const Tube> tube_;
  double fraction_;
  bool is_r2_;
  ob::Cost bound_;
  ompl::RNG rng_;
};

}  // namespace

Tube::Tube(std::vector<Vec2> path, double radius, Vec2 lo, Vec2 hi)
    : path_(std::move(path)), radius_(radius), lo_(lo), hi_(hi) {
  if (path_.empty()) throw core::InputError("guidance: the tube's path is empty");
  if (!std::isfinite(radius_) || radius_ <= 0.0)
    throw core::InputError("guidance: the tube's radius must be positive, got " +
                           std::to_string(radius_));
  cumulative_.assign(path_.size(), 0.0);
  for (std::size_t k = 1; k < path_.size(); ++k)
    cumulative_[k] = cumulative_[k - 1] + world::distance(path_[k - 1], path_[k]);
}

Vec2 Tube::sample(ompl::RNG& rng) const {
  Vec2 on = path_.front();
  const double total = cumulative_.back();
  if (total > 0.0) {
    const double s = rng.uniformReal(0.0, total);
    const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
    const std::size_t k = std::clamp<std::size_t>(
        static_cast<std::size_t>(it - cumulative_.begin()), 1, path_.size() - 1);
    const double piece = cumulative_[k] - cumulative_[k - 1];
    const double t = piece > 0.0 ? std::clamp((s - cumulative_[k - 1]) / piece, 0.0, 1.0) : 0.0;
    on = path_[k - 1] + t * (path_[k] - path_[k - 1]);
  }
  // Uniform in the disc: radius sqrt(u) r.
  const double r = radius_ * std::sqrt(rng.uniform01());
  const double a = rng.uniformReal(-world::kPi, world::kPi);
  const Vec2 p{on.x + r * std::cos(a), on.y + r * std::sin(a)};
  return {std::clamp(p.x, lo_.x, hi_.x), std::clamp(p.y, lo_.y, hi_.y)};
}

double Tube::distance(Vec2 p) const {
  double best = world::distance(p, path_.front());
  for (std::size_t k = 1; k < path_.size(); ++k) {
    const Vec2 a = path_[k - 1], d = path_[k] - path_[k - 1];
    const double l2 = d.x * d.x + d.y * d.y;
    const double t =
        l2 > 0.0 ? std::clamp(((p.x - a.x) * d.x + (p.y - a.y) * d.y) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, world::distance(p, a + t * d));
  }
  return best;
}

ob::StateSamplerAllocator guidedStateSamplerAllocator(std::shared_ptr<const Tube> tube,
                                                      double fraction, bool is_r2) {
  return [tube = std::move(tube), fraction, is_r2](const ob::StateSpace* space) {
    return std::make_shared<GuidedStateSampler>(space, tube, fraction, is_r2);
  };
}

ob::InformedSamplerPtr guidedInformedSampler(const ob::ProblemDefinitionPtr& pdef,
                                             unsigned int max_calls, ob::InformedSamplerPtr base,
                                             std::shared_ptr<const Tube> tube, double fraction,
                                             bool is_r2, double bound) {
  return std::make_shared<GuidedInformedSampler>(pdef, max_calls, std::move(base), std::move(tube),
                                                 fraction, is_r2, bound);
}

std::optional<std::vector<Vec2>> gridGuide(GridPlanner& grid, Vec2 start, Vec2 goal,
                                           double required, double time_limit,
                                           const std::function<bool()>& cancel) {
  PlanRequest request;
  request.time_limit = std::max(time_limit, 1e-3);
  request.robot_radius = required;
  request.cancel = cancel;
  const PlanResult r = grid.plan({start.x, start.y, 0.0}, {goal.x, goal.y, 0.0}, request);
  if (!r.solved()) return std::nullopt;
  std::vector<Vec2> out;
  out.reserve(r.path.size());
  for (const auto& p : r.path) out.push_back(p.position());
  return out;
}

}  // namespace detail

void GuidanceConfig::validate() const {
  auto fail = [](const char* field, const char* must, double v) {
    throw core::InputError(std::string("guidance: field '") + field + "' must be " + must +
                           ", got " + std::to_string(v));
  };
  if (!std::isfinite(tube_radius_cells) || tube_radius_cells <= 0.0)
    fail("tube_radius_cells", "positive", tube_radius_cells);
  if (!std::isfinite(tube_fraction) || tube_fraction < 0.0 || tube_fraction >= 1.0)
    fail("tube_fraction", "in [0, 1)", tube_fraction);
}

std::vector<Vec2> sampleGuidedPositions(const std::vector<Vec2>& guide, double tube_radius, Vec2 lo,
                                        Vec2 hi, double tube_fraction, std::size_t count,
                                        std::uint32_t seed) {
  if (!std::isfinite(tube_fraction) || tube_fraction < 0.0 || tube_fraction > 1.0)
    throw core::InputError("guidance: tube_fraction must be in [0, 1], got " +
                           std::to_string(tube_fraction));
  if (!(lo.x < hi.x) || !(lo.y < hi.y)) throw core::InputError("guidance: empty box");
  if (count > detail::kMaxSamples)
    throw core::InputError("guidance: at most " + std::to_string(detail::kMaxSamples) +
                           " samples, got " + std::to_string(count));
  detail::initOmplOnce();
  detail::reseedOmpl(seed == 0 ? 1u : seed);
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, lo.x);
  bounds.setLow(1, lo.y);
  bounds.setHigh(0, hi.x);
  bounds.setHigh(1, hi.y);
  space->setBounds(bounds);
  auto tube = std::make_shared<const detail::Tube>(guide, tube_radius, lo, hi);
  space->setStateSamplerAllocator(detail::guidedStateSamplerAllocator(tube, tube_fraction, true));
  const ob::StateSamplerPtr sampler = space->allocStateSampler();
  ob::State* s = space->allocState();
  std::vector<Vec2> out;
  out.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    sampler->sampleUniform(s);
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    out.push_back({v->values[0], v->values[1]});
  }
  space->freeState(s);
  return out;
}

}  // namespace hybridnav::planning
