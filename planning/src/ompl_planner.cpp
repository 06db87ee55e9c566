// OmplPlanner: space, problem, planner and post-processing of one query. The OMPL pieces are in
// ompl_components.*, the heuristic-search guidance in ompl_guidance.*.
#include "hybridnav/planning/ompl_planner.hpp"

#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/sst/SST.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>

#include "clearance_field.hpp"
#include "hybridnav/core/error.hpp"
#include "hybridnav/mapping/occupancy_map.hpp"
#include "ompl_components.hpp"
#include "ompl_guidance.hpp"
#include "path_smoothing.hpp"

namespace hybridnav::planning {
namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;
using detail::ClearanceField;
using detail::ClearanceMotionValidator;
using detail::ClearanceValidityChecker;
using detail::findPlanner;
using detail::LengthClearanceObjective;
using detail::LengthObjective;
using detail::omplYaw;
using detail::polylineLength;
using detail::positionOf;
using detail::XyProjection;
using world::Vec2;

namespace {

constexpr double kAutoRangeCells = 15.0;             // automatic extension range (cells)
constexpr std::size_t kMaxGuideVertices = 1u << 22;  // bound on a guide handed to planAlong

/// The exact solution of least cost under the objective; null when there is none.
ob::PathPtr bestExactSolution(const ob::ProblemDefinition& pdef,
                              const ob::OptimizationObjectivePtr& objective) {
  ob::PathPtr best;
  double best_cost = std::numeric_limits<double>::infinity();
  for (const ob::PlannerSolution& solution : pdef.getSolutions()) {
    if (solution.approximate_ || !solution.path_) continue;
    const double c = solution.path_->cost(objective).value();
    if (c < best_cost) {
      best_cost = c;
      best = solution.path_;
    }
  }
  return best;
}

/// The query's configuration space over the map's box.
ob::StateSpacePtr makeSpace(const OmplPlannerConfig& config, const ClearanceField& field) {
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
  return space;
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
    throw core::InputError(os.str());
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
  positive(smooth_spacing_cells, "smooth_spacing_cells");
  nonNegative(smooth_curvature_weight, "smooth_curvature_weight");
  nonNegative(smooth_clearance_weight, "smooth_clearance_weight");
  nonNegative(smooth_clearance_buffer_cells, "smooth_clearance_buffer_cells");
  nonNegative(smooth_max_length_increase, "smooth_max_length_increase");
  if (smooth_max_evaluations < 1)
    fail("smooth_max_evaluations", "at least 1", smooth_max_evaluations);
  nonNegative(curve_spacing, "curve_spacing");
  positive(max_clearance, "max_clearance");
  guidance.validate();
}

const std::vector<std::string>& OmplPlanner::plannerNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& [n, f] : detail::plannerTable()) out.push_back(n);
    return out;
  }();
  return names;
}

namespace {

double seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

/// The positions of a geometric path's states, in order.
std::vector<Vec2> positionsOf(const og::PathGeometric& path, bool is_r2) {
  std::vector<Vec2> out;
  for (std::size_t k = 0; k < path.getStateCount(); ++k)
    out.push_back(positionOf(path.getState(k), is_r2));
  return out;
}

/// One query's OMPL problem: the space and its information, the problem definition with the
/// start and goal, and the objective.
struct Problem {
  ob::StateSpacePtr space;
  ob::SpaceInformationPtr si;
  ob::ProblemDefinitionPtr pdef;
  std::shared_ptr<LengthObjective> objective;
  bool is_r2 = false;     ///< R2 (else an SE2-type space)
  bool straight = false;  ///< motions are straight segments (R2, SE2)
};

}  // namespace

struct OmplPlanner::Impl {
  OmplPlannerConfig config;
  ClearanceField field;
  std::unique_ptr<GridPlanner> grid_search;  // the guidance's grid search, when enabled
  OmplPlanStats stats;
  std::uint64_t queries = 0;

  Impl(const world::OccupancyGrid& grid, OmplPlannerConfig c)
      : config(std::move(c)), field(grid, config.unknown_is_free, config.max_clearance) {
    resetGridSearch(grid);
  }

  void resetGridSearch(const world::OccupancyGrid& grid) {
    if (!config.guidance.enabled) return;
    grid_search = std::make_unique<GridPlanner>(
        std::make_shared<const world::OccupancyGrid>(grid),
        GridPlannerConfig{config.guidance.search, config.unknown_is_free});
  }

  double checkStep() const {
    return config.collision_check_resolution > 0.0 ? config.collision_check_resolution
                                                   : 0.5 * field.resolution();
  }
  double minStep() const { return 0.01 * field.resolution(); }
  /// \brief True once the wall-clock cap has passed (remembered in stats.time_capped).
  bool capReached(Clock::time_point cap) {
    if (!stats.time_capped && Clock::now() >= cap) stats.time_capped = true;
    return stats.time_capped;
  }

  bool polylineValid(const std::vector<Vec2>& points, double required) const {
    if (points.empty()) return false;
    if (points.size() == 1) return field.valid(points.front(), required);
    for (std::size_t k = 1; k < points.size(); ++k)
      if (!field.segmentValid(points[k - 1], points[k], required, minStep(), checkStep()))
        return false;
    return true;
  }

  /// A query; `guide` replaces the grid search when given.
  PlanResult plan(const world::Pose2D& start, const world::Pose2D& goal, const PlanRequest& request,
                  const std::vector<Vec2>* guide);
  /// The query's space (validity at `required` clearance, the xy projection), start, goal and
  /// objective.
  Problem makeProblem(const world::Pose2D& start, const world::Pose2D& goal, double required) const;
  /// The configured OMPL planner on the problem's space, its range and SST radii scaled to the
  /// map.
  ob::PlannerPtr makeOmplPlanner(const Problem& problem) const;
  /// Runs the planner until its work budget is spent, the request is cancelled or the cap
  /// passes (stats record which, and the evaluations made).
  ob::PlannerStatus solveWithBudget(ob::Planner& planner, const Problem& problem,
                                    const PlanRequest& request, Clock::time_point cap,
                                    bool& cancelled);
  /// A curved (Dubins, Reeds-Shepp) path as poses at the configured spacing.
  std::vector<world::Pose2D> curvePoses(og::PathGeometric& path) const;
  /// OMPL's simplification of a planner's path (not of a guided one), stopped by the cap.
  void simplify(og::PathGeometric& path, const Problem& problem,
                const std::function<bool()>& stop) const;
  /// Shortcuts (length objective) and smoothing of an R2 / SE2 path, in place; false when
  /// cancelled.
  bool refineStraight(std::vector<Vec2>& points, double required, Clock::time_point cap,
                      const std::function<bool()>& cancel);
  /// Installs the guidance on the query's space and objective: the tube samplers, and the taut
  /// guide as a first solution when the map accepts it. Returns the seed's path, if any.
  ob::PathPtr guide(const ob::SpaceInformationPtr& si, const ob::ProblemDefinitionPtr& pdef,
                    const std::shared_ptr<LengthObjective>& objective, const world::Pose2D& start,
                    const world::Pose2D& goal, double required, double time_limit,
                    const std::function<bool()>& cancel, const std::vector<Vec2>* given);
};

OmplPlanner::OmplPlanner(const world::OccupancyGrid& belief, OmplPlannerConfig config) {
  config.validate();
  if (belief.width() <= 0 || belief.height() <= 0)
    throw core::InputError("ompl planner: the map is empty");
  detail::initOmplOnce();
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
  std::string n = c.planner;
  if (c.guidance.enabled) n += c.guidance.seed_solution ? "+guided" : "+tube";
  if (c.space == StateSpaceKind::R2) return n;
  return n + "-" + std::string(toString(c.space));
}

bool OmplPlanner::updateMap(const world::OccupancyGrid& belief) {
  if (impl_->field.sameGeometry(belief)) {
    impl_->field.update(belief);
    if (impl_->grid_search) impl_->grid_search->updateMap(belief);
  } else {
    if (belief.width() <= 0 || belief.height() <= 0)
      throw core::InputError("ompl planner: the map is empty");
    impl_->field =
        ClearanceField(belief, impl_->config.unknown_is_free, impl_->config.max_clearance);
    impl_->resetGridSearch(belief);
  }
  return true;
}

bool OmplPlanner::pathValid(const std::vector<world::Pose2D>& path, double radius) const {
  if (!std::isfinite(radius) || radius < 0.0)
    throw core::InputError("ompl planner: pathValid radius must be non-negative, got " +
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
    throw core::InputError("ompl planner: start and goal must be finite");
  return impl_->plan(start, goal, request, nullptr);
}

PlanResult OmplPlanner::planAlong(const world::Pose2D& start, const world::Pose2D& goal,
                                  const PlanRequest& request, const std::vector<Vec2>& guide) {
  request.validate();
  if (!world::isFinite(start) || !world::isFinite(goal))
    throw core::InputError("ompl planner: start and goal must be finite");
  if (guide.empty()) throw core::InputError("ompl planner: the guide path is empty");
  if (guide.size() > kMaxGuideVertices)
    throw core::InputError("ompl planner: the guide path has " + std::to_string(guide.size()) +
                           " vertices, more than " + std::to_string(kMaxGuideVertices));
  for (const Vec2& p : guide)
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      throw core::InputError("ompl planner: the guide path must be finite");
  return impl_->plan(start, goal, request, &guide);
}

PlanResult OmplPlanner::Impl::plan(const world::Pose2D& start, const world::Pose2D& goal,
                                   const PlanRequest& request, const std::vector<Vec2>* given) {
  const auto t0 = Clock::now();
  const std::uint64_t query = queries++;
  stats = {};
  PlanResult result;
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
  detail::reseedOmpl(detail::querySeed(config.seed, query));
  const Problem problem = makeProblem(start, goal, required);
  const ob::PlannerPtr planner = makeOmplPlanner(problem);
  // The wall-clock cap; the result is fixed by the work budget unless the cap is hit first.
  const auto cap = t0 + std::chrono::duration_cast<Clock::duration>(
                            std::chrono::duration<double>(request.time_limit));
  auto capHit = [&] { return capReached(cap); };
  ob::PathPtr seed;
  if (given || config.guidance.enabled)
    seed =
        guide(problem.si, problem.pdef, problem.objective, start, goal, required,
              std::max(0.0, request.time_limit - seconds(Clock::now() - t0)), cancelPolled, given);
  if (cancelled) return finish(PlanStatus::Cancelled);
  if (!seed && !given && config.guidance.enabled && capHit()) return finish(PlanStatus::TimeCap);
  planner->setProblemDefinition(problem.pdef);
  planner->setup();
  // Some planners (LazyPRM) free their graph's states only in clear(), not when destroyed.
  struct ClearOnExit {
    ob::Planner& planner;
    ~ClearOnExit() { planner.clear(); }
  } clear_on_exit{*planner};

  const ob::PlannerStatus status = solveWithBudget(*planner, problem, request, cap, cancelled);
  if (cancelled) return finish(PlanStatus::Cancelled);

  stats.planner_solved = status == ob::PlannerStatus::EXACT_SOLUTION;
  // With a seed, the cheapest exact solution the problem definition holds, seed or planner's.
  const ob::PathPtr best = seed ? bestExactSolution(*problem.pdef, problem.objective) : nullptr;
  stats.seed_kept = seed && best == seed;
  const bool exact = stats.planner_solved || best;
  const bool approximate = status == ob::PlannerStatus::APPROXIMATE_SOLUTION;
  if (!exact && !(approximate && config.allow_approximate)) {
    if (stats.time_capped) return finish(PlanStatus::TimeCap);
    return finish(approximate || status == ob::PlannerStatus::TIMEOUT ? PlanStatus::Timeout
                                                                      : PlanStatus::NoPath);
  }
  auto* solution = (best ? best : problem.pdef->getSolutionPath())->as<og::PathGeometric>();
  og::PathGeometric path(*solution);
  stats.raw_vertices = path.getStateCount();
  stats.raw_length =
      problem.straight ? polylineLength(positionsOf(path, problem.is_r2)) : path.length();

  const auto t_post = Clock::now();
  // Guided paths skip OMPL's simplifier: on the long paths guidance is for, its first round alone
  // (which ignores the time limit) takes seconds over hundreds of vertices; they still get the
  // shortcuts and the smoothing below.
  if (config.simplify && !stats.guided) {
    // The simplifier stops by itself when a round improves nothing; the cap only guards it.
    simplify(path, problem, [&] { return cancelPolled() || capHit(); });
    if (cancelled) return finish(PlanStatus::Cancelled);
  }

  if (problem.straight) {
    std::vector<Vec2> points = positionsOf(path, problem.is_r2);
    // The simplifier keeps the exact endpoints; guard against a goal reached within tolerance.
    if (exact) points.back() = goal.position();
    if (!refineStraight(points, required, cap, cancelPolled)) return finish(PlanStatus::Cancelled);
    result.path = detail::withHeadings(points, start, goal);
  } else {
    stats.simplified_length = path.length();
    result.path = curvePoses(path);
  }
  stats.postprocess_time_s = seconds(Clock::now() - t_post);
  result.cost = pathLength(result.path);
  if (stats.time_capped) return finish(PlanStatus::TimeCap);
  return finish(exact ? PlanStatus::Exact : PlanStatus::Approximate);
}

Problem OmplPlanner::Impl::makeProblem(const world::Pose2D& start, const world::Pose2D& goal,
                                       double required) const {
  Problem p;
  p.is_r2 = config.space == StateSpaceKind::R2;
  p.straight = p.is_r2 || config.space == StateSpaceKind::SE2;
  const bool is_r2 = p.is_r2, straight = p.straight;
  const ob::StateSpacePtr space = makeSpace(config, field);
  p.space = space;
  auto si = std::make_shared<ob::SpaceInformation>(space);
  p.si = si;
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
  p.pdef = pdef;
  pdef->setStartAndGoalStates(s_start, s_goal);
  std::shared_ptr<LengthObjective> objective;
  if (config.objective == ObjectiveKind::PathLength)
    objective = std::make_shared<LengthObjective>(si, !is_r2);
  else
    objective = std::make_shared<LengthClearanceObjective>(
        si, !is_r2, field, config.clearance_weight, is_r2, straight);
  pdef->setOptimizationObjective(objective);
  p.objective = objective;
  return p;
}

ob::PlannerPtr OmplPlanner::Impl::makeOmplPlanner(const Problem& problem) const {
  ob::PlannerPtr planner = findPlanner(config.planner)(problem.si);
  if (planner->params().hasParam("range")) {
    // OMPL's default (a fifth of the space's extent) makes all-or-nothing extensions fail almost
    // always in cluttered grids.
    const double range = config.range > 0.0 ? config.range
                                            : std::min(0.2 * problem.space->getMaximumExtent(),
                                                       kAutoRangeCells * field.resolution());
    planner->params().setParam("range", std::to_string(range));
  }
  if (auto* sst = dynamic_cast<og::SST*>(planner.get())) {
    // SST's defaults (5 and 3) are absolute; scale them with the map.
    const double selection = 0.02 * problem.space->getMaximumExtent();
    sst->setSelectionRadius(selection);
    sst->setPruningRadius(0.5 * selection);
  }
  return planner;
}

ob::PlannerStatus OmplPlanner::Impl::solveWithBudget(ob::Planner& planner, const Problem& problem,
                                                     const PlanRequest& request,
                                                     Clock::time_point cap, bool& cancelled) {
  // Work first (the count must advance on every evaluation), then cancellation, then the cap.
  const std::uint64_t budget =
      request.iterations
          ? request.iterations
          : detail::defaultIterations(config.planner, problem.is_r2, request.time_limit);
  // Atomic: PRM-type planners evaluate the condition from a second thread.
  std::atomic<std::uint64_t> evaluations{0};
  std::atomic<bool> capped{false}, cancel_seen{false};
  const ob::PlannerTerminationCondition ptc([&] {
    if (evaluations.fetch_add(1, std::memory_order_relaxed) >= budget) return true;
    if (request.cancel && request.cancel()) {
      cancel_seen.store(true);
      return true;
    }
    if (Clock::now() >= cap) capped.store(true);
    return capped.load();
  });
  const auto t_solve = Clock::now();
  const ob::PlannerStatus status = planner.solve(ptc);
  stats.planner_time_s = seconds(Clock::now() - t_solve);
  stats.ompl_status = status.asString();
  stats.iterations = std::min<std::uint64_t>(evaluations.load(), budget);
  if (capped.load()) stats.time_capped = true;
  if (cancel_seen.load()) cancelled = true;
  return status;
}

void OmplPlanner::Impl::simplify(og::PathGeometric& path, const Problem& problem,
                                 const std::function<bool()>& stop) const {
  og::PathSimplifier simplifier(problem.si, problem.pdef->getGoal(), problem.objective);
  const ob::PlannerTerminationCondition post_ptc(stop);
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
}

std::vector<world::Pose2D> OmplPlanner::Impl::curvePoses(og::PathGeometric& path) const {
  const double spacing = config.curve_spacing > 0.0 ? config.curve_spacing : field.resolution();
  path.interpolate(static_cast<unsigned>(std::ceil(path.length() / spacing)) + 1u);
  std::vector<world::Pose2D> poses;
  for (std::size_t k = 0; k < path.getStateCount(); ++k) {
    const auto* st = path.getState(k)->as<ob::SE2StateSpace::StateType>();
    poses.push_back({st->getX(), st->getY(), world::wrapAngle(st->getYaw())});
  }
  return poses;
}

bool OmplPlanner::Impl::refineStraight(std::vector<Vec2>& points, double required,
                                       Clock::time_point cap, const std::function<bool()>& cancel) {
  auto capHit = [&] { return capReached(cap); };
  if (config.simplify && config.objective == ObjectiveKind::PathLength) {
    const double step = checkStep();
    // The shortcuts are O(n log n) visibility checks; past the cap later pairs count as not
    // visible, which keeps the path as it is (and the query reports the cap).
    points = detail::pullTaut(points, field.resolution(), [&](Vec2 a, Vec2 b) {
      if (capHit()) return false;
      return field.segmentValid(a, b, required, minStep(), step);
    });
  }
  stats.simplified_length = polylineLength(points);
  if (config.smooth && points.size() > 2 && !capHit()) {
    detail::SmoothingSettings s;
    s.spacing = config.smooth_spacing_cells * field.resolution();
    s.curvature_weight = config.smooth_curvature_weight;
    s.clearance_weight = config.smooth_clearance_weight;
    s.target_clearance = required + config.smooth_clearance_buffer_cells * field.resolution();
    const bool with_clearance = config.objective == ObjectiveKind::PathLengthClearance;
    s.objective_clearance_weight = with_clearance ? config.clearance_weight : 0.0;
    s.max_evaluations = config.smooth_max_evaluations;
    // Bounded by evaluations; the time is the cap's rest, an outer guard reported as such.
    s.max_time_s = std::max(0.005, std::chrono::duration<double>(cap - Clock::now()).count());
    s.stop = [&] { return cancel() || capHit(); };  // NLopt's own maxtime is not honoured
    detail::SmoothingOutcome smoothed = detail::smoothPath(points, field, s);
    if (cancel()) return false;
    capHit();
    stats.smoothing_tried = true;
    stats.smoothing_evaluations = smoothed.evaluations;
    stats.smoothed_length = polylineLength(smoothed.points);
    // Accepted when valid and the planner's objective is not worse than allowed.
    auto cost = [&](const std::vector<Vec2>& p) {
      return polylineLength(p) +
             (with_clearance ? config.clearance_weight * detail::clearanceIntegral(p, field) : 0.0);
    };
    // Past the cap the (long) validity check of the smoothed path is skipped: it is kept out.
    if (!capHit() &&
        cost(smoothed.points) <= cost(points) * (1.0 + config.smooth_max_length_increase) &&
        polylineValid(smoothed.points, required)) {
      stats.smoothing_accepted = true;
      points = std::move(smoothed.points);
    }
  }
  return true;
}

ob::PathPtr OmplPlanner::Impl::guide(const ob::SpaceInformationPtr& si,
                                     const ob::ProblemDefinitionPtr& pdef,
                                     const std::shared_ptr<LengthObjective>& objective,
                                     const world::Pose2D& start, const world::Pose2D& goal,
                                     double required, double time_limit,
                                     const std::function<bool()>& cancel,
                                     const std::vector<Vec2>* given) {
  const GuidanceConfig& g = config.guidance;
  std::optional<std::vector<Vec2>> poly;
  if (given)
    poly = *given;
  else if (grid_search)
    poly = detail::gridGuide(*grid_search, start.position(), goal.position(), required, time_limit,
                             cancel);
  if (!poly || poly->empty()) return nullptr;
  stats.guided = true;
  stats.guide_length = polylineLength(*poly);
  const bool is_r2 = config.space == StateSpaceKind::R2;
  auto tube = std::make_shared<const detail::Tube>(
      *poly, required + g.tube_radius_cells * field.resolution(), field.origin(),
      field.maxCorner());
  si->getStateSpace()->setStateSamplerAllocator(
      detail::guidedStateSamplerAllocator(tube, g.tube_fraction, is_r2));

  ob::PathPtr seed;
  double bound = std::numeric_limits<double>::infinity();
  const bool straight = is_r2 || config.space == StateSpaceKind::SE2;
  if (g.seed_solution && straight) {
    std::vector<Vec2> points = *poly;
    if (!(points.front() == start.position())) points.insert(points.begin(), start.position());
    if (!(points.back() == goal.position())) points.push_back(goal.position());
    // The seed's shortcuts are O(n log n) checks over a long guide: past the cap they stop and
    // the query reports TimeCap (no seed is added).
    const auto cap = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(time_limit));
    points = detail::pullTaut(points, field.resolution(), [&](Vec2 a, Vec2 b) {
      if (capReached(cap)) return false;
      return field.segmentValid(a, b, required, minStep(), checkStep());
    });
    if (!stats.time_capped && polylineValid(points, required)) {
      const std::vector<world::Pose2D> poses = detail::withHeadings(points, start, goal);
      auto path = std::make_shared<og::PathGeometric>(si);
      ob::State* state = si->allocState();
      for (const world::Pose2D& p : poses) {
        if (is_r2) {
          state->as<ob::RealVectorStateSpace::StateType>()->values[0] = p.x;
          state->as<ob::RealVectorStateSpace::StateType>()->values[1] = p.y;
        } else {
          state->as<ob::SE2StateSpace::StateType>()->setXY(p.x, p.y);
          state->as<ob::SE2StateSpace::StateType>()->setYaw(omplYaw(p.theta));
        }
        path->append(state);
      }
      si->freeState(state);
      pdef->addSolutionPath(path, false, 0.0, "grid search");
      // A valid path's cost bounds the optimum: informed samples beyond it are wasted.
      bound = path->cost(objective).value() * (1.0 + 1e-9);
      seed = path;
      stats.seeded = true;
    }
  }
  objective->setInformedSamplerWrap(
      [tube, fraction = g.tube_fraction, is_r2, bound](
          const ob::ProblemDefinitionPtr& p, unsigned int max_calls, ob::InformedSamplerPtr base) {
        return detail::guidedInformedSampler(p, max_calls, std::move(base), tube, fraction, is_r2,
                                             bound);
      });
  return seed;
}

}  // namespace hybridnav::planning
