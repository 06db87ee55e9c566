// The planner table includes every OMPL planner header (each costs seconds of compile time).
#include "ompl_components.hpp"

#include "hybridnav/planning/limits.hpp"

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

#include <mutex>

#include "hybridnav/core/error.hpp"

namespace hybridnav::planning::detail {
namespace og = ompl::geometric;

namespace {

template <typename P>
PlannerFactory make() {
  return [](const ob::SpaceInformationPtr& si) { return std::make_shared<P>(si); };
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Planners by name.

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
  throw core::InputError("ompl planner: field 'planner' must be one of " + names + "; got " +
                         core::quote(name));
}

std::uint64_t defaultIterations(const std::string& name, bool r2, double time_limit) {
  // Termination-condition evaluations per second, measured on arena.map with both cores busy
  // (plan-bench --iterations 50000). Planners that stop at their first solution evaluate it
  // cheaply and rarely need the budget; the asymptotically optimal ones spend all of it.
  static const std::vector<std::pair<std::string, double>> rates = {
      {"RRTstar", 16000},    {"InformedRRTstar", 10000}, {"SORRTstar", 10000}, {"RRTsharp", 10000},
      {"RRTXstatic", 10000}, {"LBTRRT", 2000},           {"AITstar", 15000},   {"PRMstar", 40000},
      {"PRM", 100000},       {"LazyPRMstar", 2000},      {"LazyPRM", 2000},    {"SST", 120000},
      {"BITstar", 20000},    {"ABITstar", 20000}};
  double rate = 100000;  // first-solution planners (RRTConnect, RRT, KPIECE1, EST, FMT, ...)
  for (const auto& [n, r] : rates)
    if (n == name) rate = r;
  const double budget = std::ceil(0.5 * time_limit * rate * (r2 ? 1.0 : 0.1));
  return static_cast<std::uint64_t>(
      std::clamp(budget, 100.0, static_cast<double>(kMaxPlanIterations)));
}

// ---------------------------------------------------------------------------------------------
// Determinism and console.

void initOmplOnce() {
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::setLogLevel(ompl::msg::LOG_ERROR); });
}

void reseedOmpl(std::uint32_t seed) {
  static std::mutex mutex;
  const std::lock_guard lock(mutex);
  const ompl::msg::LogLevel level = ompl::msg::getLogLevel();
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);  // OMPL reports re-seeding as an error
  ompl::RNG::setSeed(seed);
  ompl::msg::setLogLevel(level);
}

std::uint32_t querySeed(std::uint32_t seed, std::uint64_t k) {
  std::uint64_t z = (static_cast<std::uint64_t>(seed) << 32) ^ k;
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<std::uint32_t>(z % 2147483646ull) + 1u;
}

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

double omplYaw(double theta) {
  const double w = world::wrapAngle(theta);
  return w >= world::kPi ? -world::kPi : w;
}

double polylineLength(const std::vector<Vec2>& points) {
  double l = 0.0;
  for (std::size_t k = 1; k < points.size(); ++k) l += world::distance(points[k - 1], points[k]);
  return l;
}

}  // namespace hybridnav::planning::detail
