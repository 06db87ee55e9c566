// Determinism by construction: a query's path depends on its inputs, the seed and the work
// budget, never on how fast the machine runs it. Each query runs once on a quiet machine and
// once beside threads that keep both cores busy; the paths must agree to the bit.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "hybridnav/core/error.hpp"
#include "hybridnav/planning/limits.hpp"
#include "hybridnav/planning/ompl_planner.hpp"
#include "hybridnav/planning/planner_registry.hpp"
#include "planner_test_maps.hpp"
#include "test_support.hpp"

using namespace hybridnav;
using planning::PlanRequest;
using planning::PlanResult;
using planning::PlanStatus;
using world::Pose2D;

namespace {

/// Three queries of one planner (so the per-query re-seeding is covered too).
std::vector<PlanResult> queries(const std::string& name) {
  auto grid = std::make_shared<const world::OccupancyGrid>(test::wallMap(6));
  planning::PlannerOptions options;
  options.seed = 5;
  auto planner = planning::makePlanner(name, grid, options);
  PlanRequest request;
  request.time_limit = 60.0;  // the cap, far beyond the work
  request.robot_radius = 0.15;
  request.iterations = 3000;
  std::vector<PlanResult> out;
  const Pose2D starts[] = {{0.4, 0.4, 0.0}, {3.6, 0.4, 1.0}, {0.4, 3.6, -1.0}};
  const Pose2D goals[] = {{3.6, 3.6, 0.0}, {0.4, 3.5, 2.0}, {3.5, 0.5, 0.5}};
  for (int q = 0; q < 3; ++q) out.push_back(planner->plan(starts[q], goals[q], request));
  return out;
}

void expectSame(const std::vector<PlanResult>& a, const std::vector<PlanResult>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t q = 0; q < a.size(); ++q) {
    EXPECT_EQ(a[q].status, b[q].status) << "query " << q;
    ASSERT_EQ(a[q].path.size(), b[q].path.size()) << "query " << q;
    for (std::size_t k = 0; k < a[q].path.size(); ++k) {
      EXPECT_EQ(a[q].path[k].x, b[q].path[k].x) << "query " << q << " vertex " << k;
      EXPECT_EQ(a[q].path[k].y, b[q].path[k].y) << "query " << q << " vertex " << k;
    }
    EXPECT_EQ(a[q].cost, b[q].cost) << "query " << q;
  }
}

class PlanDeterminism : public ::testing::TestWithParam<std::string> {};

TEST_P(PlanDeterminism, SamePathsOnAQuietAndABusyMachine) {
  const std::vector<PlanResult> quiet = queries(GetParam());
  for (const PlanResult& r : quiet) ASSERT_TRUE(r.solved()) << planning::toString(r.status);
  std::vector<PlanResult> busy;
  {
    const test::BusyLoad load(2);
    busy = queries(GetParam());
  }
  expectSame(quiet, busy);
}

// The default planner, an optimising planner that spends its whole budget, and its guided form.
INSTANTIATE_TEST_SUITE_P(Planners, PlanDeterminism,
                         ::testing::Values("RRTConnect+guided", "RRTstar", "BITstar+guided"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (c == '+') c = '_';
                           return n;
                         });

TEST(PlanDeterminism, TheBudgetDecidesAndTheCapIsReported) {
  auto grid = std::make_shared<const world::OccupancyGrid>(test::wallMap(6));
  planning::OmplPlanner planner(*grid, {.planner = "RRTstar"});
  PlanRequest request;
  request.time_limit = 60.0;
  request.robot_radius = 0.15;
  request.iterations = 500;
  const PlanResult small = planner.plan({0.4, 0.4, 0.0}, {3.6, 3.6, 0.0}, request);
  ASSERT_TRUE(small.solved()) << planning::toString(small.status);
  // The termination condition counts the planner's work: it stops at the budget exactly.
  EXPECT_EQ(planner.lastPlanStats().iterations, 500u);
  EXPECT_FALSE(planner.lastPlanStats().time_capped);
  // A cap far below the work stops the query and says so.
  request.iterations = 1000000000ull;
  request.time_limit = 0.05;
  const PlanResult capped = planner.plan({0.4, 0.4, 0.0}, {3.6, 3.6, 0.0}, request);
  EXPECT_EQ(capped.status, PlanStatus::TimeCap);
  EXPECT_TRUE(planner.lastPlanStats().time_capped);
  EXPECT_EQ(planning::toString(PlanStatus::TimeCap), "time_cap");
}

TEST(PlanDeterminism, AnAbsurdBudgetIsRefused) {
  PlanRequest request;
  request.iterations = planning::kMaxPlanIterations + 1;
  EXPECT_THROW(request.validate(), core::InputError);
}

}  // namespace
