// Internal: the OMPL pieces of OmplPlanner (planners by name, determinism, validity, objectives).
// Included only by the planning module's OMPL translation units.
#pragma once

#include <ompl/base/MotionValidator.h>
#include <ompl/base/Planner.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/samplers/InformedStateSampler.h>
#include <ompl/base/samplers/informed/RejectionInfSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "clearance_field.hpp"
#include "hybridnav/world/geometry.hpp"

namespace hybridnav::planning::detail {
namespace ob = ompl::base;
using world::Vec2;

// ---------------------------------------------------------------------------------------------
// Planners by name.

using PlannerFactory = std::function<ob::PlannerPtr(const ob::SpaceInformationPtr&)>;

/// OMPL's geometric planners by name, in the order OmplPlanner::plannerNames() lists them.
const std::vector<std::pair<std::string, PlannerFactory>>& plannerTable();
/// The factory of a planner; throws InputError listing the names on an unknown one.
const PlannerFactory& findPlanner(const std::string& name);
/// \brief The work budget a query of `name` gets when the request names none: its
/// termination-condition evaluations in about half of `time_limit` on a loaded reference
/// machine (2 cores, both busy). A fixed number for a given time limit, so that the path does
/// not depend on the clock; the time limit stays the wall-clock cap.
/// Outside R2 (heading, curves, rejection sampling) an evaluation costs about ten times more.
std::uint64_t defaultIterations(const std::string& name, bool r2, double time_limit);

// ---------------------------------------------------------------------------------------------
// Determinism and console.

/// OMPL's console limited to errors, once per process.
void initOmplOnce();
/// Re-seeds OMPL's process-wide seed generator; RNGs created afterwards draw from it in order.
void reseedOmpl(std::uint32_t seed);
/// A non-zero 31-bit seed for the k-th query of a planner seeded with `seed` (splitmix64).
std::uint32_t querySeed(std::uint32_t seed, std::uint64_t k);

// ---------------------------------------------------------------------------------------------
// Paths.

/// Poses through the points: the start's and goal's headings at the ends, else along the path.
std::vector<world::Pose2D> withHeadings(const std::vector<Vec2>& points, const world::Pose2D& start,
                                        const world::Pose2D& goal);
/// OMPL's SO(2) is [-pi, pi); hybridnav's angles are (-pi, pi].
double omplYaw(double theta);
double polylineLength(const std::vector<Vec2>& points);

// ---------------------------------------------------------------------------------------------
// Validity.

inline Vec2 positionOf(const ob::State* s, bool is_r2) {
  if (is_r2) {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    return {v->values[0], v->values[1]};
  }
  const auto* v = s->as<ob::SE2StateSpace::StateType>();
  return {v->getX(), v->getY()};
}

/// Projection onto (x, y) for the KPIECE family, cells of 1/20 of the map a side (OMPL's usual
/// choice). Registered for every space: OMPL 1.5's R^n identity projection trips an Eigen
/// assertion when the library is built with assertions on.
class XyProjection final : public ob::ProjectionEvaluator {
 public:
  XyProjection(const ob::StateSpacePtr& space, Vec2 cell, bool is_r2)
      : ob::ProjectionEvaluator(space), cell_(cell), is_r2_(is_r2) {}
  unsigned int getDimension() const override { return 2; }
  void defaultCellSizes() override { cellSizes_ = {cell_.x, cell_.y}; }
  void project(const ob::State* s, Eigen::Ref<Eigen::VectorXd> projection) const override {
    const Vec2 p = positionOf(s, is_r2_);
    projection[0] = p.x;
    projection[1] = p.y;
  }

 private:
  Vec2 cell_;
  bool is_r2_;
};

class ClearanceValidityChecker final : public ob::StateValidityChecker {
 public:
  ClearanceValidityChecker(const ob::SpaceInformationPtr& si, const ClearanceField& field,
                           double required, bool is_r2)
      : ob::StateValidityChecker(si), field_(field), required_(required), is_r2_(is_r2) {}
  bool isValid(const ob::State* s) const override {
    return field_.valid(positionOf(s, is_r2_), required_);
  }
  double clearance(const ob::State* s) const override {
    return field_.exact(positionOf(s, is_r2_), field_.maxDistance()) - required_;
  }

 private:
  const ClearanceField& field_;
  double required_;
  bool is_r2_;
};

/// Certifies a whole motion by stepping along it (arc length) by the clearance surplus, which is
/// safe because clearance is 1-Lipschitz in position and position is 1-Lipschitz in arc length.
class ClearanceMotionValidator final : public ob::MotionValidator {
 public:
  ClearanceMotionValidator(const ob::SpaceInformationPtr& si, const ClearanceField& field,
                           double required, double min_step, double max_step, bool is_r2,
                           bool straight)
      : ob::MotionValidator(si),
        field_(field),
        required_(required),
        min_step_(min_step),
        max_step_(max_step),
        is_r2_(is_r2),
        straight_(straight) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    double last = 0.0;
    const bool ok = trace(s1, s2, last);
    ok ? ++valid_ : ++invalid_;
    return ok;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    double last = 0.0;
    const bool ok = trace(s1, s2, last);
    if (!ok) {
      if (last_valid.first) si_->getStateSpace()->interpolate(s1, s2, last, last_valid.first);
      last_valid.second = last;
    }
    ok ? ++valid_ : ++invalid_;
    return ok;
  }

 private:
  /// Walks from s1 to s2; on failure `last` is the fraction of the last certified point.
  bool trace(const ob::State* s1, const ob::State* s2, double& last) const {
    if (!si_->isValid(s2)) {
      last = 0.0;
      return false;
    }
    const Vec2 a = positionOf(s1, is_r2_), b = positionOf(s2, is_r2_);
    const double length = straight_ ? world::distance(a, b) : si_->distance(s1, s2);
    if (!(length > 0.0)) return true;
    ob::State* work = straight_ ? nullptr : si_->allocState();
    double s = 0.0;
    bool ok = true;
    last = 0.0;
    while (true) {
      const double t = s / length;
      Vec2 p;
      if (straight_) {
        p = a + t * (b - a);
      } else {
        si_->getStateSpace()->interpolate(s1, s2, t, work);
        p = positionOf(work, is_r2_);
      }
      const double step = field_.safeStep(p, required_, min_step_);
      if (step < 0.0) {
        ok = false;
        break;
      }
      last = t;
      if (s >= length) break;
      s = std::min(length, s + std::min(step, max_step_));
    }
    if (work) si_->freeState(work);
    return ok;
  }

  const ClearanceField& field_;
  double required_, min_step_, max_step_;
  bool is_r2_, straight_;
};

// ---------------------------------------------------------------------------------------------
// Objectives.

/// Path length. Outside R2 the informed sampler is OMPL's rejection sampler: BIT*'s batches of
/// direct informed samples miss the centre of the ellipse in SE(2) in OMPL 1.5, and the direct
/// sampler does not apply to Dubins / Reeds-Shepp lengths.
///
/// A wrap, when set, replaces the informed sampler of every request by wrap(pdef, max_calls,
/// sampler) (the heuristic-search guidance's hook, ompl_guidance.hpp).
class LengthObjective : public ob::PathLengthOptimizationObjective {
 public:
  using InformedSamplerWrap = std::function<ob::InformedSamplerPtr(
      const ob::ProblemDefinitionPtr&, unsigned int, ob::InformedSamplerPtr)>;

  LengthObjective(const ob::SpaceInformationPtr& si, bool rejection_sampling)
      : ob::PathLengthOptimizationObjective(si), rejection_(rejection_sampling) {}
  ob::InformedSamplerPtr allocInformedStateSampler(const ob::ProblemDefinitionPtr& pdef,
                                                   unsigned int max_calls) const final {
    ob::InformedSamplerPtr base = baseInformedSampler(pdef, max_calls);
    return wrap_ ? wrap_(pdef, max_calls, std::move(base)) : base;
  }
  void setInformedSamplerWrap(InformedSamplerWrap wrap) { wrap_ = std::move(wrap); }

 protected:
  virtual ob::InformedSamplerPtr baseInformedSampler(const ob::ProblemDefinitionPtr& pdef,
                                                     unsigned int max_calls) const {
    if (rejection_) return std::make_shared<ob::RejectionInfSampler>(pdef, max_calls);
    return ob::PathLengthOptimizationObjective::allocInformedStateSampler(pdef, max_calls);
  }

 private:
  bool rejection_;
  InformedSamplerWrap wrap_;
};

/// Uniform samples over the whole space behind the informed-sampler interface: every request
/// succeeds. Used with the clearance objective, whose costs the path-length ellipse does not
/// bound; OMPL 1.5's informed samplers retry without end when a cost slice holds no state.
class UniformInfSampler final : public ob::InformedSampler {
 public:
  UniformInfSampler(const ob::ProblemDefinitionPtr& pdef, unsigned int max_calls)
      : ob::InformedSampler(pdef, max_calls), base_(space_->allocDefaultStateSampler()) {}
  bool sampleUniform(ob::State* s, const ob::Cost&) override {
    base_->sampleUniform(s);
    return true;
  }
  bool sampleUniform(ob::State* s, const ob::Cost&, const ob::Cost&) override {
    base_->sampleUniform(s);
    return true;
  }
  bool hasInformedMeasure() const override { return false; }
  double getInformedMeasure(const ob::Cost&) const override { return space_->getMeasure(); }

 private:
  ob::StateSamplerPtr base_;
};

/// Length plus w * integral of ds / (clearance + cell) along each motion (trapezoid rule at about
/// one cell, over the distance map's smooth estimate). Every extra term is positive, so the path
/// length heuristics of the base class stay admissible.
class LengthClearanceObjective final : public LengthObjective {
 public:
  LengthClearanceObjective(const ob::SpaceInformationPtr& si, bool rejection_sampling,
                           const ClearanceField& field, double weight, bool is_r2, bool straight)
      : LengthObjective(si, rejection_sampling),
        field_(field),
        weight_(weight),
        is_r2_(is_r2),
        straight_(straight) {
    description_ = "Path length + clearance";
  }

  ob::InformedSamplerPtr baseInformedSampler(const ob::ProblemDefinitionPtr& pdef,
                                             unsigned int max_calls) const override {
    return std::make_shared<UniformInfSampler>(pdef, max_calls);
  }

  ob::Cost motionCost(const ob::State* s1, const ob::State* s2) const override {
    const double length = si_->distance(s1, s2);
    const double cell = field_.resolution();
    const Vec2 a = positionOf(s1, is_r2_), b = positionOf(s2, is_r2_);
    const double arc = straight_ ? world::distance(a, b) : length;
    const int pieces = std::max(1, static_cast<int>(std::ceil(arc / cell)));
    ob::State* work = straight_ ? nullptr : si_->allocState();
    double integral = 0.0;
    for (int k = 0; k <= pieces; ++k) {
      const double t = static_cast<double>(k) / pieces;
      Vec2 p;
      if (straight_) {
        p = a + t * (b - a);
      } else {
        si_->getStateSpace()->interpolate(s1, s2, t, work);
        p = positionOf(work, is_r2_);
      }
      const double f = 1.0 / (field_.estimate(p) + cell);
      integral += (k == 0 || k == pieces) ? 0.5 * f : f;
    }
    if (work) si_->freeState(work);
    return ob::Cost(length + weight_ * integral * arc / pieces);
  }

 private:
  const ClearanceField& field_;
  double weight_;
  bool is_r2_, straight_;
};

}  // namespace hybridnav::planning::detail
