// Every OMPL include of hybridnav is in this file (each costs seconds of compile time).
#include "hybridnav/planning/ompl_planner.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/samplers/InformedStateSampler.h>
#include <ompl/base/samplers/informed/RejectionInfSampler.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/est/BiEST.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/fmt/BFMT.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/AITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/LBTRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTXstatic.h>
#include <ompl/geometric/planners/rrt/RRTsharp.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/SORRTstar.h>
#include <ompl/geometric/planners/rrt/TRRT.h>
#include <ompl/geometric/planners/sst/SST.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>

#include "clearance_field.hpp"
#include "hybridnav/mapping/occupancy_map.hpp"
#include "hybridnav/world/error.hpp"
#include "path_smoothing.hpp"

namespace hybridnav::planning {
namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;
using detail::ClearanceField;
using world::Vec2;

namespace {

constexpr double kAutoRangeCells = 15.0;  // automatic extension range (cells)

// ---------------------------------------------------------------------------------------------
// Planners by name.

using PlannerFactory = std::function<ob::PlannerPtr(const ob::SpaceInformationPtr&)>;

template <typename P>
PlannerFactory make() {
  return [](const ob::SpaceInformationPtr& si) { return std::make_shared<P>(si); };
}

const std::vector<std::pair<std::string, PlannerFactory>>& plannerTable() {
  static const std::vector<std::pair<std::string, PlannerFactory>> table = {
      {"RRTConnect", make<og::RRTConnect>()},
      {"RRT", make<og::RRT>()},
      {"RRTstar", make<og::RRTstar>()},
      {"InformedRRTstar", make<og::InformedRRTstar>()},
      {"SORRTstar", make<og::SORRTstar>()},
      {"RRTsharp", make<og::RRTsharp>()},
      {"RRTXstatic", make<og::RRTXstatic>()},
      {"LBTRRT", make<og::LBTRRT>()},
      {"TRRT", make<og::TRRT>()},
      {"BiTRRT", make<og::BiTRRT>()},
      {"BITstar", make<og::BITstar>()},
      {"ABITstar", make<og::ABITstar>()},
      {"AITstar", make<og::AITstar>()},
      {"PRM", make<og::PRM>()},
      {"PRMstar", make<og::PRMstar>()},
      {"LazyPRM", make<og::LazyPRM>()},
      {"LazyPRMstar", make<og::LazyPRMstar>()},
      {"FMT", make<og::FMT>()},
      {"BFMT", make<og::BFMT>()},
      {"KPIECE1", make<og::KPIECE1>()},
      {"BKPIECE1", make<og::BKPIECE1>()},
      {"LBKPIECE1", make<og::LBKPIECE1>()},
      {"EST", make<og::EST>()},
      {"BiEST", make<og::BiEST>()},
      {"SST", make<og::SST>()},
  };
  return table;
}

const PlannerFactory& findPlanner(const std::string& name) {
  for (const auto& [n, f] : plannerTable())
    if (n == name) return f;
  std::string names;
  for (const auto& [n, f] : plannerTable()) names += (names.empty() ? "" : ", ") + n;
  throw world::InputError("ompl planner: field 'planner' must be one of " + names + "; got " +
                          world::quote(name));
}

// ---------------------------------------------------------------------------------------------
// Determinism and console.

void initOmplOnce() {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_ERROR); });
}

/// Re-seeds OMPL's process-wide seed generator; RNGs created afterwards draw from it in order.
void reseedOmpl(std::uint32_t seed) {
  static std::mutex mutex;
  const std::lock_guard lock(mutex);
  const ompl::msg::LogLevel level = ompl::msg::getLogLevel();
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);  // OMPL reports re-seeding as an error
  ompl::RNG::setSeed(seed);
  ompl::msg::setLogLevel(level);
}

/// A non-zero 31-bit seed for the k-th query of a planner seeded with `seed` (splitmix64).
std::uint32_t querySeed(std::uint32_t seed, std::uint64_t k) {
  std::uint64_t z = (static_cast<std::uint64_t>(seed) << 32) ^ k;
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<std::uint32_t>(z % 2147483646ull) + 1u;
}

// ---------------------------------------------------------------------------------------------
// Validity.

Vec2 positionOf(const ob::State* s, bool is_r2) {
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
class LengthObjective : public ob::PathLengthOptimizationObjective {
 public:
  LengthObjective(const ob::SpaceInformationPtr& si, bool rejection_sampling)
      : ob::PathLengthOptimizationObjective(si), rejection_(rejection_sampling) {}
  ob::InformedSamplerPtr allocInformedStateSampler(const ob::ProblemDefinitionPtr& pdef,
                                                   unsigned int max_calls) const override {
    if (rejection_) return std::make_shared<ob::RejectionInfSampler>(pdef, max_calls);
    return ob::PathLengthOptimizationObjective::allocInformedStateSampler(pdef, max_calls);
  }

 private:
  bool rejection_;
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

  ob::InformedSamplerPtr allocInformedStateSampler(const ob::ProblemDefinitionPtr& pdef,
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

// ---------------------------------------------------------------------------------------------

std::vector<world::Pose2D> withHeadings(const std::vector<Vec2>& points, const world::Pose2D& start,
                                        const world::Pose2D& goal) {
  std::vector<world::Pose2D> out;
  out.reserve(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    double heading = goal.theta;
    if (k == 0) {
      heading = start.theta;
    } else if (k + 1 < points.size()) {
      const Vec2 d = points[k + 1] - points[k];
      heading = std::atan2(d.y, d.x);
    }
    out.push_back({points[k].x, points[k].y, world::wrapAngle(heading)});
  }
  return out;
}

/// OMPL's SO(2) is [-pi, pi); hybridnav's angles are (-pi, pi].
double omplYaw(double theta) {
  const double w = world::wrapAngle(theta);
  return w >= world::kPi ? -world::kPi : w;
}

double polylineLength(const std::vector<Vec2>& points) {
  double l = 0.0;
  for (std::size_t k = 1; k < points.size(); ++k) l += world::distance(points[k - 1], points[k]);
  return l;
}

}  // namespace

// -----------------------------------------------------------------------------------------------

std::string_view toString(StateSpaceKind kind) {
  switch (kind) {
    case StateSpaceKind::R2:
      return "r2";
    case StateSpaceKind::SE2:
      return "se2";
    case StateSpaceKind::ReedsShepp:
      return "reedsshepp";
    case StateSpaceKind::Dubins:
      return "dubins";
  }
  return "unknown";
}

std::string_view toString(ObjectiveKind kind) {
  switch (kind) {
    case ObjectiveKind::PathLength:
      return "length";
    case ObjectiveKind::PathLengthClearance:
      return "length_clearance";
  }
  return "unknown";
}

void OmplPlannerConfig::validate() const {
  auto fail = [](const std::string& field, const std::string& must, double value) {
    std::ostringstream os;
    os << "ompl planner: field '" << field << "' must be " << must << ", got " << value;
    throw world::InputError(os.str());
  };
  auto positive = [&](double v, const char* field) {
    if (!std::isfinite(v) || v <= 0.0) fail(field, "positive", v);
  };
  auto nonNegative = [&](double v, const char* field) {
    if (!std::isfinite(v) || v < 0.0) fail(field, "non-negative", v);
  };
  findPlanner(planner);
  positive(turning_radius, "turning_radius");
  nonNegative(clearance_weight, "clearance_weight");
  nonNegative(collision_check_resolution, "collision_check_resolution");
  nonNegative(range, "range");
  if (seed == 0) fail("seed", "non-zero", 0);
  if (!std::isfinite(postprocess_fraction) || postprocess_fraction < 0.0 ||
      postprocess_fraction > 0.9)
    fail("postprocess_fraction", "in [0, 0.9]", postprocess_fraction);
  positive(smooth_spacing_cells, "smooth_spacing_cells");
  nonNegative(smooth_curvature_weight, "smooth_curvature_weight");
  nonNegative(smooth_clearance_weight, "smooth_clearance_weight");
  nonNegative(smooth_clearance_buffer_cells, "smooth_clearance_buffer_cells");
  nonNegative(smooth_max_length_increase, "smooth_max_length_increase");
  if (smooth_max_evaluations < 1)
    fail("smooth_max_evaluations", "at least 1", smooth_max_evaluations);
  nonNegative(curve_spacing, "curve_spacing");
  positive(max_clearance, "max_clearance");
}

const std::vector<std::string>& OmplPlanner::plannerNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& [n, f] : plannerTable()) out.push_back(n);
    return out;
  }();
  return names;
}

struct OmplPlanner::Impl {
  OmplPlannerConfig config;
  ClearanceField field;
  OmplPlanStats stats;
  std::uint64_t queries = 0;

  Impl(const world::OccupancyGrid& grid, OmplPlannerConfig c)
      : config(std::move(c)), field(grid, config.unknown_is_free, config.max_clearance) {}

  double checkStep() const {
    return config.collision_check_resolution > 0.0 ? config.collision_check_resolution
                                                   : 0.5 * field.resolution();
  }
  double minStep() const { return 0.01 * field.resolution(); }

  bool polylineValid(const std::vector<Vec2>& points, double required) const {
    if (points.empty()) return false;
    if (points.size() == 1) return field.valid(points.front(), required);
    for (std::size_t k = 1; k < points.size(); ++k)
      if (!field.segmentValid(points[k - 1], points[k], required, minStep(), checkStep()))
        return false;
    return true;
  }

  PlanResult plan(const world::Pose2D& start, const world::Pose2D& goal,
                  const PlanRequest& request);
};

OmplPlanner::OmplPlanner(const world::OccupancyGrid& belief, OmplPlannerConfig config) {
  config.validate();
  if (belief.width() <= 0 || belief.height() <= 0)
    throw world::InputError("ompl planner: the map is empty");
  initOmplOnce();
  impl_ = std::make_unique<Impl>(belief, std::move(config));
}

OmplPlanner OmplPlanner::fromMap(const mapping::OccupancyMap& map, OmplPlannerConfig config) {
  return OmplPlanner(map.toGrid(), std::move(config));
}

OmplPlanner::~OmplPlanner() = default;
OmplPlanner::OmplPlanner(OmplPlanner&&) noexcept = default;
OmplPlanner& OmplPlanner::operator=(OmplPlanner&&) noexcept = default;

std::string OmplPlanner::name() const {
  const auto& c = impl_->config;
  if (c.space == StateSpaceKind::R2) return c.planner;
  return c.planner + "-" + std::string(toString(c.space));
}

bool OmplPlanner::updateMap(const world::OccupancyGrid& belief) {
  if (impl_->field.sameGeometry(belief)) {
    impl_->field.update(belief);
  } else {
    if (belief.width() <= 0 || belief.height() <= 0)
      throw world::InputError("ompl planner: the map is empty");
    impl_->field =
        ClearanceField(belief, impl_->config.unknown_is_free, impl_->config.max_clearance);
  }
  return true;
}

bool OmplPlanner::pathValid(const std::vector<world::Pose2D>& path, double radius) const {
  if (!std::isfinite(radius) || radius < 0.0)
    throw world::InputError("ompl planner: pathValid radius must be non-negative, got " +
                            std::to_string(radius));
  std::vector<Vec2> points;
  points.reserve(path.size());
  for (const auto& p : path) points.push_back(p.position());
  return impl_->polylineValid(points, std::max(radius, impl_->minStep()));
}

double OmplPlanner::clearance(world::Vec2 p) const {
  return impl_->field.exact(p, impl_->config.max_clearance);
}

const OmplPlannerConfig& OmplPlanner::config() const {
  return impl_->config;
}

const OmplPlanStats& OmplPlanner::lastPlanStats() const {
  return impl_->stats;
}

PlanResult OmplPlanner::plan(const world::Pose2D& start, const world::Pose2D& goal,
                             const PlanRequest& request) {
  request.validate();
  if (!world::isFinite(start) || !world::isFinite(goal))
    throw world::InputError("ompl planner: start and goal must be finite");
  return impl_->plan(start, goal, request);
}

PlanResult OmplPlanner::Impl::plan(const world::Pose2D& start, const world::Pose2D& goal,
                                   const PlanRequest& request) {
  const auto t0 = Clock::now();
  const std::uint64_t query = queries++;
  stats = {};
  PlanResult result;
  auto seconds = [](Clock::duration d) { return std::chrono::duration<double>(d).count(); };
  auto finish = [&](PlanStatus status) {
    result.status = status;
    if (!result.solved()) {
      result.path.clear();
      result.cost = 0.0;
    }
    result.solve_time_s = seconds(Clock::now() - t0);
    return result;
  };
  // Motions are certified in steps of at least minStep(): requiring that much clearance keeps
  // even a point robot strictly outside every blocked cell between two checks.
  const double required = std::max(request.robot_radius + request.clearance_margin, minStep());
  if (!field.inBounds(start.position()) || !field.inBounds(goal.position()))
    return finish(PlanStatus::OutOfBounds);
  if (!field.valid(start.position(), required)) return finish(PlanStatus::StartOccupied);
  if (!field.valid(goal.position(), required)) return finish(PlanStatus::GoalOccupied);
  if (!field.mayConnect(start.position(), goal.position(), required))
    return finish(PlanStatus::NoPath);
  bool cancelled = false;
  auto cancelPolled = [&] {
    if (!cancelled && request.cancel && request.cancel()) cancelled = true;
    return cancelled;
  };
  if (cancelPolled()) return finish(PlanStatus::Cancelled);

  // Every OMPL object (and so every RNG) is created after re-seeding, in the same order.
  reseedOmpl(querySeed(config.seed, query));
  const bool is_r2 = config.space == StateSpaceKind::R2;
  const bool straight = is_r2 || config.space == StateSpaceKind::SE2;
  ob::StateSpacePtr space;
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, field.origin().x);
  bounds.setLow(1, field.origin().y);
  bounds.setHigh(0, field.maxCorner().x);
  bounds.setHigh(1, field.maxCorner().y);
  switch (config.space) {
    case StateSpaceKind::R2: {
      auto s = std::make_shared<ob::RealVectorStateSpace>(2);
      s->setBounds(bounds);
      space = s;
      break;
    }
    case StateSpaceKind::SE2: {
      auto s = std::make_shared<ob::SE2StateSpace>();
      s->setBounds(bounds);
      space = s;
      break;
    }
    case StateSpaceKind::ReedsShepp: {
      auto s = std::make_shared<ob::ReedsSheppStateSpace>(config.turning_radius);
      s->setBounds(bounds);
      space = s;
      break;
    }
    case StateSpaceKind::Dubins: {
      auto s = std::make_shared<ob::DubinsStateSpace>(config.turning_radius);
      s->setBounds(bounds);
      space = s;
      break;
    }
  }
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(
      std::make_shared<ClearanceValidityChecker>(si, field, required, is_r2));
  si->setMotionValidator(std::make_shared<ClearanceMotionValidator>(si, field, required, minStep(),
                                                                    checkStep(), is_r2, straight));
  si->setStateValidityCheckingResolution(
      std::clamp(checkStep() / space->getMaximumExtent(), 1e-6, 1.0));
  si->setup();
  // After setup(), which registers the spaces' own default projections.
  const Vec2 extent = field.maxCorner() - field.origin();
  auto projection = std::make_shared<XyProjection>(space, (1.0 / 20) * extent, is_r2);
  projection->setup();
  space->registerDefaultProjection(projection);

  ob::ScopedState<> s_start(space), s_goal(space);
  if (is_r2) {
    s_start[0] = start.x;
    s_start[1] = start.y;
    s_goal[0] = goal.x;
    s_goal[1] = goal.y;
  } else {
    auto* a = s_start->as<ob::SE2StateSpace::StateType>();
    a->setXY(start.x, start.y);
    a->setYaw(omplYaw(start.theta));
    auto* b = s_goal->as<ob::SE2StateSpace::StateType>();
    b->setXY(goal.x, goal.y);
    b->setYaw(omplYaw(goal.theta));
  }
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(s_start, s_goal);
  ob::OptimizationObjectivePtr objective;
  if (config.objective == ObjectiveKind::PathLength)
    objective = std::make_shared<LengthObjective>(si, !is_r2);
  else
    objective = std::make_shared<LengthClearanceObjective>(
        si, !is_r2, field, config.clearance_weight, is_r2, straight);
  pdef->setOptimizationObjective(objective);

  ob::PlannerPtr planner = findPlanner(config.planner)(si);
  if (planner->params().hasParam("range")) {
    // OMPL's default (a fifth of the space's extent) makes all-or-nothing extensions fail almost
    // always in cluttered grids.
    const double range = config.range > 0.0 ? config.range
                                            : std::min(0.2 * space->getMaximumExtent(),
                                                       kAutoRangeCells * field.resolution());
    planner->params().setParam("range", std::to_string(range));
  }
  if (auto* sst = dynamic_cast<og::SST*>(planner.get())) {
    // SST's defaults (5 and 3) are absolute; scale them with the map.
    const double selection = 0.02 * space->getMaximumExtent();
    sst->setSelectionRadius(selection);
    sst->setPruningRadius(0.5 * selection);
  }
  planner->setProblemDefinition(pdef);
  planner->setup();
  // Some planners (LazyPRM) free their graph's states only in clear(), not when destroyed.
  struct ClearOnExit {
    ob::Planner& planner;
    ~ClearOnExit() { planner.clear(); }
  } clear_on_exit{*planner};

  const bool post = config.simplify || config.smooth;
  const double plan_budget = request.time_limit * (post ? 1.0 - config.postprocess_fraction : 1.0);
  const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(request.time_limit));
  const ob::PlannerTerminationCondition ptc = ob::plannerOrTerminationCondition(
      ob::timedPlannerTerminationCondition(std::max(0.0, plan_budget - seconds(Clock::now() - t0))),
      ob::PlannerTerminationCondition(cancelPolled));
  const auto t_solve = Clock::now();
  const ob::PlannerStatus status = planner->solve(ptc);
  stats.planner_time_s = seconds(Clock::now() - t_solve);
  stats.ompl_status = status.asString();
  if (cancelled) return finish(PlanStatus::Cancelled);

  const bool exact = status == ob::PlannerStatus::EXACT_SOLUTION;
  const bool approximate = status == ob::PlannerStatus::APPROXIMATE_SOLUTION;
  if (!exact && !(approximate && config.allow_approximate)) {
    const bool out_of_time = Clock::now() >= t0 + std::chrono::duration_cast<Clock::duration>(
                                                      std::chrono::duration<double>(plan_budget));
    return finish(out_of_time || approximate || status == ob::PlannerStatus::TIMEOUT
                      ? PlanStatus::Timeout
                      : PlanStatus::NoPath);
  }
  auto* solution = pdef->getSolutionPath()->as<og::PathGeometric>();
  og::PathGeometric path(*solution);
  stats.raw_vertices = path.getStateCount();
  auto positions = [&](const og::PathGeometric& p) {
    std::vector<Vec2> out;
    for (std::size_t k = 0; k < p.getStateCount(); ++k)
      out.push_back(positionOf(p.getState(k), is_r2));
    return out;
  };
  stats.raw_length = straight ? polylineLength(positions(path)) : path.length();

  const auto t_post = Clock::now();
  if (config.simplify) {
    og::PathSimplifier simplifier(si, pdef->getGoal(), objective);
    // At most 40 % of what is left, the rest for smoothing.
    const double left =
        std::max(0.0, seconds(deadline - Clock::now())) * (config.smooth ? 0.4 : 1.0);
    const ob::PlannerTerminationCondition post_ptc = ob::plannerOrTerminationCondition(
        ob::timedPlannerTerminationCondition(left), ob::PlannerTerminationCondition(cancelPolled));
    if (config.objective == ObjectiveKind::PathLength) {
      simplifier.simplify(path, post_ptc, true);
    } else {
      // Vertex reduction and B-splines only keep validity and would pull the path back to the
      // obstacles; shortcuts and perturbations keep a change only when the objective improves.
      const double step = 2.0 * field.resolution();
      for (int round = 0; round < 10; ++round) {
        const bool shorter = simplifier.shortcutPath(path);
        const bool better = simplifier.perturbPath(path, step);
        if ((!shorter && !better) || post_ptc()) break;
      }
    }
    if (cancelled) return finish(PlanStatus::Cancelled);
  }

  if (straight) {
    std::vector<Vec2> points = positions(path);
    // The simplifier keeps the exact endpoints; guard against a goal reached within tolerance.
    if (exact) points.back() = goal.position();
    if (config.simplify && config.objective == ObjectiveKind::PathLength) {
      const double step = checkStep();
      points = detail::pullTaut(points, field.resolution(), [&](Vec2 a, Vec2 b) {
        return field.segmentValid(a, b, required, minStep(), step);
      });
    }
    stats.simplified_length = polylineLength(points);
    if (config.smooth && points.size() > 2) {
      detail::SmoothingSettings s;
      s.spacing = config.smooth_spacing_cells * field.resolution();
      s.curvature_weight = config.smooth_curvature_weight;
      s.clearance_weight = config.smooth_clearance_weight;
      s.target_clearance = required + config.smooth_clearance_buffer_cells * field.resolution();
      const bool with_clearance = config.objective == ObjectiveKind::PathLengthClearance;
      s.objective_clearance_weight = with_clearance ? config.clearance_weight : 0.0;
      s.max_evaluations = config.smooth_max_evaluations;
      s.max_time_s = std::max(0.005, seconds(deadline - Clock::now()));
      s.stop = cancelPolled;
      detail::SmoothingOutcome smoothed = detail::smoothPath(points, field, s);
      if (cancelled) return finish(PlanStatus::Cancelled);
      stats.smoothing_tried = true;
      stats.smoothing_evaluations = smoothed.evaluations;
      stats.smoothed_length = polylineLength(smoothed.points);
      // Accepted when valid and the planner's objective is not worse than allowed.
      auto cost = [&](const std::vector<Vec2>& p) {
        return polylineLength(p) +
               (with_clearance ? config.clearance_weight * detail::clearanceIntegral(p, field)
                               : 0.0);
      };
      if (cost(smoothed.points) <= cost(points) * (1.0 + config.smooth_max_length_increase) &&
          polylineValid(smoothed.points, required)) {
        stats.smoothing_accepted = true;
        points = std::move(smoothed.points);
      }
    }
    result.path = withHeadings(points, start, goal);
  } else {
    stats.simplified_length = path.length();
    const double spacing = config.curve_spacing > 0.0 ? config.curve_spacing : field.resolution();
    path.interpolate(static_cast<unsigned>(std::ceil(path.length() / spacing)) + 1u);
    for (std::size_t k = 0; k < path.getStateCount(); ++k) {
      const auto* st = path.getState(k)->as<ob::SE2StateSpace::StateType>();
      result.path.push_back({st->getX(), st->getY(), world::wrapAngle(st->getYaw())});
    }
  }
  stats.postprocess_time_s = seconds(Clock::now() - t_post);
  result.cost = pathLength(result.path);
  return finish(exact ? PlanStatus::Exact : PlanStatus::Approximate);
}

}  // namespace hybridnav::planning
